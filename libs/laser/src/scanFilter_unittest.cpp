/* Tests of the fast paths of filterScan() and segmentScan(): per-thread beam
 * tables and work vectors must never change a result, and the shortcuts
 * (closed-form merge test, squared-distance cluster breaks) must give the
 * answer of the exact computation even at its thresholds. */
#include <gtest/gtest.h>
#include <gvgmap/laser/scanFilter.h>
#include <gvgmap/laser/segmentation.h>
#include <mrpt/poses/CPose3D.h>
#include <syntheticScan.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <thread>

using namespace gvgmap::laser;
using gvgmap::test::castScan;
using gvgmap::test::TWall;
using mrpt::poses::CPose3D;

namespace
{
std::vector<TWall> room()
{
	return {
	    {{-3, 1.2}, {6, 1.2}},
	    {{-3, -0.9}, {6, -0.9}},
	    {{6, -0.9}, {6, 1.2}},
	    {{2, 0.3}, {2.4, 0.5}}};
}

bool sameBits(double a, double b)
{
	return std::memcmp(&a, &b, sizeof a) == 0;
}

/** filterScan() against its definition: every valid return composed with
 * the full 3D sensor pose (bit for bit) and its bearing from the sensor. */
void expectMatchesDefinition(
    const mrpt::obs::CObservation2DRangeScan& scan, const TFilteredScan& f)
{
	const auto& sp = scan.sensorPose;
	size_t valid = 0;
	for (const auto& p : f.points)
	{
		const auto i = static_cast<size_t>(p.beam);
		ASSERT_LT(i, scan.getScanSize());
		const double r = scan.getScanRange(i);
		const double a = scan.getScanAngle(i);
		double gx, gy, gz;
		sp.composePoint(r * std::cos(a), r * std::sin(a), 0.0, gx, gy, gz);
		EXPECT_TRUE(sameBits(p.x, gx)) << "beam " << i;
		EXPECT_TRUE(sameBits(p.y, gy)) << "beam " << i;
		EXPECT_TRUE(sameBits(p.range, r));
		EXPECT_NEAR(p.angle, std::atan2(gy - sp.y(), gx - sp.x()), 1e-12);
		EXPECT_LE(std::abs(p.angle), M_PI);
		valid++;
	}
	EXPECT_EQ(valid + f.numInvalid, scan.getScanSize());
}

bool sameResult(const TFilteredScan& a, const TFilteredScan& b)
{
	if (a.points.size() != b.points.size() || a.freeRange != b.freeRange ||
	    a.numInvalid != b.numInvalid ||
	    !sameBits(a.firstBeamBearing, b.firstBeamBearing) ||
	    !sameBits(a.beamStep, b.beamStep))
		return false;
	for (size_t i = 0; i < a.points.size(); i++)
		if (!sameBits(a.points[i].x, b.points[i].x) ||
		    !sameBits(a.points[i].y, b.points[i].y) ||
		    !sameBits(a.points[i].angle, b.points[i].angle) ||
		    a.points[i].beam != b.points[i].beam)
			return false;
	return true;
}

bool sameResult(const TSegmentation& a, const TSegmentation& b)
{
	if (a.segments.size() != b.segments.size() ||
	    a.isolatedPoints.size() != b.isolatedPoints.size())
		return false;
	for (size_t k = 0; k < a.segments.size(); k++)
	{
		const auto &s = a.segments[k], &t = b.segments[k];
		if (!sameBits(s.theta, t.theta) || !sameBits(s.rho, t.rho) ||
		    !sameBits(s.rmse, t.rmse) || !sameBits(s.p0.x, t.p0.x) ||
		    !sameBits(s.p1.y, t.p1.y) || s.firstPoint != t.firstPoint ||
		    s.lastPoint != t.lastPoint || s.end0 != t.end0 ||
		    s.end1 != t.end1 || !sameBits(s.cov(1, 1), t.cov(1, 1)))
			return false;
	}
	for (size_t i = 0; i < a.isolatedPoints.size(); i++)
		if (!sameBits(a.isolatedPoints[i].x, b.isolatedPoints[i].x))
			return false;
	return true;
}

/** Scans of several layouts and sensor mountings (more than the beam-table
 * cache holds). */
std::vector<mrpt::obs::CObservation2DRangeScan> variedScans()
{
	std::vector<mrpt::obs::CObservation2DRangeScan> v;
	const CPose3D poses[] = {
	    {},
	    {0.3, 0.1, 0.2, 0.4, 0, 0},
	    {0.1, -0.05, 0.2, 0, 0, M_PI},  // upside down
	    {0, 0, 0.3, 0.2, 0.03, 0},      // pitched
	    {-0.2, 0, 0.2, M_PI, 0, 0}};    // looking backwards
	for (const auto& p : poses)
	{
		v.push_back(castScan(room(), 361, M_PI, true, p, 0.01));
		v.push_back(castScan(room(), 181, M_PI, false, p, 0.01));
		v.push_back(
		    castScan(room(), 683, 240 * M_PI / 180, true, p, 0.01, 5.0));
	}
	v[1].setScanRange(7, std::numeric_limits<float>::quiet_NaN());
	v[2].setScanRange(9, std::numeric_limits<float>::infinity());
	return v;
}

/** A scan given directly as ordered returns (robot frame, sensor at 0). */
TFilteredScan scanOfPoints(
    const std::vector<mrpt::math::TPoint2D>& pts, double aperture)
{
	TFilteredScan f;
	f.numBeams = pts.size();
	f.aperture = aperture;
	f.maxRange = 30;
	for (size_t i = 0; i < pts.size(); i++)
	{
		TScanPoint p;
		p.x = pts[i].x;
		p.y = pts[i].y;
		p.range = std::hypot(p.x, p.y);
		p.angle = std::atan2(p.y, p.x);
		p.beam = static_cast<int>(i);
		f.points.push_back(p);
	}
	return f;
}
}  // namespace

TEST(scanFilter, matchesTheFullPoseCompositionForAnyLayout)
{
	const auto scans = variedScans();
	TScanFilterOptions o;
	o.exclusion_zones.emplace_back(0.3, 0.4);
	// Twice round: the second pass hits or refills the cached beam tables.
	for (int pass = 0; pass < 2; pass++)
		for (const auto& s : scans)
			expectMatchesDefinition(s, filterScan(s, o));
}

TEST(scanFilter, resultsDoNotDependOnWhatWasFilteredBefore)
{
	const auto scans = variedScans();
	std::vector<TFilteredScan> first;
	for (const auto& s : scans)
		first.push_back(filterScan(s, {}));
	// Interleaved layouts, in reverse order, and from another thread.
	for (size_t k = scans.size(); k-- > 0;)
	{
		EXPECT_TRUE(sameResult(filterScan(scans[k], {}), first[k]));
		EXPECT_TRUE(sameResult(filterScan(scans[0], {}), first[0]));
	}
	std::vector<TFilteredScan> other(scans.size());
	std::thread t(
	    [&]()
	    {
		    for (size_t k = 0; k < scans.size(); k++)
			    other[k] = filterScan(scans[scans.size() - 1 - k], {});
	    });
	t.join();
	for (size_t k = 0; k < scans.size(); k++)
		EXPECT_TRUE(sameResult(other[k], first[scans.size() - 1 - k]));
}

TEST(segmentScan, resultsDoNotDependOnWhatWasSegmentedBefore)
{
	const auto scans = variedScans();
	std::vector<TFilteredScan> f;
	std::vector<TSegmentation> first;
	for (const auto& s : scans)
	{
		f.push_back(filterScan(s, {}));
		first.push_back(segmentScan(f.back(), {}));
		EXPECT_FALSE(first.back().segments.empty());
	}
	for (size_t k = scans.size(); k-- > 0;)
		EXPECT_TRUE(sameResult(segmentScan(f[k], {}), first[k]));
	const TFilteredScan empty;
	EXPECT_TRUE(segmentScan(empty, {}).segments.empty());
	EXPECT_TRUE(sameResult(segmentScan(f[3], {}), first[3]));
}

TEST(segmentScan, mergeTestIsTheFitRmseAtItsThreshold)
{
	// One cluster bent at a shallow corner: split into two straight arms,
	// which merge iff the rmse of one line through all points is strictly
	// below merge_rmse, exactly as fitSegment() computes it.
	std::vector<mrpt::math::TPoint2D> pts;
	for (int i = 0; i <= 40; i++)
	{
		const double t = i / 40.0;  // (2, -1) -> (2.2, 0) -> (2, 1)
		pts.emplace_back(2 + 0.2 * (1 - std::abs(2 * t - 1)), -1 + 2 * t);
	}
	const auto f = scanOfPoints(pts, 0.9);
	const double rmseAll = fitSegment(f.points, 0, pts.size() - 1, 0.01).rmse;
	TSegmentationOptions o;
	o.merge_rmse = rmseAll;
	EXPECT_EQ(segmentScan(f, o).segments.size(), 2u);
	o.merge_rmse = std::nextafter(rmseAll, 1.0);
	EXPECT_EQ(segmentScan(f, o).segments.size(), 1u);
	o.merge_rmse = 0.5 * rmseAll;
	EXPECT_EQ(segmentScan(f, o).segments.size(), 2u);
	o.merge_rmse = 2 * rmseAll;
	EXPECT_EQ(segmentScan(f, o).segments.size(), 1u);
}

TEST(segmentScan, clusterBreakIsStrictlyBeyondBreakDistance)
{
	// A straight wall at x = 2 sampled every 2 cm with one gap: the gap
	// breaks the cluster only when longer than break_distance.
	auto wall = [](double gap)
	{
		std::vector<mrpt::math::TPoint2D> pts;
		for (int i = 0; i < 30; i++)
			pts.emplace_back(2, -1 + 0.02 * i);
		const double y0 = pts.back().y + gap;
		for (int i = 0; i < 30; i++)
			pts.emplace_back(2, y0 + 0.02 * i);
		return pts;
	};
	const auto f = scanOfPoints(wall(0.25), 0.5);
	// The gap as the original test computed it: hypot() of the two points.
	const double gap = std::hypot(
	    f.points[30].x - f.points[29].x, f.points[30].y - f.points[29].y);
	TSegmentationOptions o;
	o.break_angle_factor = 0;  // the limit is break_distance alone
	o.break_distance = gap;
	EXPECT_EQ(segmentScan(f, o).segments.size(), 1u);
	o.break_distance = std::nextafter(gap, 0.0);
	EXPECT_EQ(segmentScan(f, o).segments.size(), 2u);
}
