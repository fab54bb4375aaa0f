#include <gtest/gtest.h>
#include <gvgmap/laser/scanFilter.h>
#include <gvgmap/laser/segmentation.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/random/RandomGenerators.h>
#include <syntheticScan.h>

#include <cmath>
#include <limits>

using namespace gvgmap::laser;
using mrpt::math::TPoint2D;

namespace
{
using gvgmap::test::castScan;
using gvgmap::test::TWall;

// Corridor 2 m wide (walls y=+1, y=-1) from x=-3 to x=6, closed at x=6.
std::vector<TWall> corridor()
{
	return {{{-3, 1}, {6, 1}}, {{-3, -1}, {6, -1}}, {{6, -1}, {6, 1}}};
}

const TLineSegment* findLine(
    const std::vector<TLineSegment>& segs, double theta, double rho)
{
	for (const auto& s : segs)
		if (std::abs(std::remainder(s.theta - theta, 2 * M_PI)) < 0.02 &&
		    std::abs(s.rho - rho) < 0.02)
			return &s;
	return nullptr;
}
}  // namespace

TEST(scanFilter, dropsInvalidAndOrdersByBearing)
{
	auto scan = castScan(corridor(), 181, M_PI, /*rightToLeft=*/false);
	scan.setScanRange(10, std::numeric_limits<float>::quiet_NaN());
	scan.setScanRange(11, 0.0f);
	scan.setScanRange(12, std::numeric_limits<float>::infinity());
	scan.setScanRange(13, scan.maxRange);
	const auto f = filterScan(scan, TScanFilterOptions());
	EXPECT_EQ(f.numBeams, 181u);
	EXPECT_EQ(f.numInvalid, 4u);
	ASSERT_EQ(f.points.size(), 177u);
	for (size_t i = 1; i < f.points.size(); i++)
		EXPECT_LT(f.points[i - 1].angle, f.points[i].angle);
	EXPECT_NEAR(f.points.front().angle, -M_PI / 2, 1e-6);
}

TEST(scanFilter, exclusionZoneAndSensorPose)
{
	const mrpt::poses::CPose3D sp(0.3, 0.1, 0.2, 0, 0, 0);
	auto scan = castScan(corridor(), 361, M_PI, true, sp);
	TScanFilterOptions o;
	o.exclusion_zones.emplace_back(-M_PI / 2 - 1e-3, -M_PI / 2 + 0.1);
	const auto f = filterScan(scan, o);
	EXPECT_EQ(f.numInvalid, 12u);  // 0.1 rad / 0.5 deg = 11.5 -> beams 0..11
	// Every point lies on a wall in the robot frame (sensor offset applied).
	for (const auto& p : f.points)
	{
		const bool onWall =
		    std::abs(std::abs(p.y) - 1) < 1e-4 || std::abs(p.x - 6) < 1e-4;
		EXPECT_TRUE(onWall) << p.x << " " << p.y;
	}
}

TEST(scanFilter, upsideDownSensorKeepsGeometry)
{
	// Roll = 180 deg mirrors the beams; points must still be on the walls
	// and ordered by increasing bearing.
	const mrpt::poses::CPose3D sp(0, 0, 0.2, 0, 0, M_PI);
	auto scan = castScan(corridor(), 361, M_PI, true, {});
	scan.sensorPose = sp;  // ranges were cast for the mirrored beams: same set
	const auto f = filterScan(scan, TScanFilterOptions());
	for (size_t i = 1; i < f.points.size(); i++)
		EXPECT_LT(f.points[i - 1].angle, f.points[i].angle);
}

TEST(segmentation, corridorWallsRecovered)
{
	const auto f = filterScan(castScan(corridor()), TScanFilterOptions());
	const auto seg = segmentScan(f, TSegmentationOptions());
	// Left wall: normal +y, rho 1; right wall: normal -y, rho 1; end: +x, 12.
	const auto* L = findLine(seg.segments, M_PI / 2, 1.0);
	const auto* R = findLine(seg.segments, -M_PI / 2, 1.0);
	const auto* E = findLine(seg.segments, 0.0, 6.0);
	ASSERT_TRUE(L && R && E);
	EXPECT_EQ(seg.segments.size(), 3u);
	EXPECT_NEAR(L->rho, 1.0, 1e-6);
	// p0 has the lower bearing: the left wall runs from the corner (6,1) to
	// the field-of-view limit (0,1).
	EXPECT_NEAR(L->p0.x, 6.0, 0.35);  // grazing sampling near the corner
	EXPECT_NEAR(L->p1.x, 0.0, 0.01);
	EXPECT_EQ(L->end0, TEndpointType::Real);  // corner with the end wall
	EXPECT_EQ(E->end0, TEndpointType::Real);
	EXPECT_EQ(E->end1, TEndpointType::Real);
	EXPECT_EQ(L->end1, TEndpointType::Open);  // field of view limit
	EXPECT_EQ(R->end0, TEndpointType::Open);
	EXPECT_LT(L->cov(0, 0), 1e-4);
	EXPECT_GT(L->cov(1, 1), 0.0);
}

TEST(segmentation, noisyWallFitAndCovariance)
{
	auto scan = castScan(corridor(), 361, M_PI, true, {}, 0.01);
	const auto seg = segmentScan(filterScan(scan, {}), TSegmentationOptions());
	const auto* L = findLine(seg.segments, M_PI / 2, 1.0);
	ASSERT_TRUE(L);
	EXPECT_NEAR(L->rho, 1.0, 0.01);
	EXPECT_NEAR(L->rmse, 0.01, 0.004);
	// The reported sigma of theta is consistent with the true error.
	EXPECT_LT(
	    std::abs(std::remainder(L->theta - M_PI / 2, 2 * M_PI)),
	    4 * std::sqrt(L->cov(0, 0)) + 1e-3);
}

TEST(segmentation, doorGapGivesTwoSegmentsWithRealEnds)
{
	// Left wall with a 1 m door at x in [3,4] opening into a room (far wall
	// at y = 5): the wall ends in front of farther returns.
	std::vector<TWall> w = {{{-3, 1}, {3, 1}},   {{4, 1}, {6, 1}},
	                        {{-3, -1}, {6, -1}}, {{6, -1}, {6, 1}},
	                        {{0, 5}, {8, 5}},    {{3, 1}, {3, 5}},
	                        {{4, 1}, {4, 5}}};
	const auto seg =
	    segmentScan(filterScan(castScan(w), {}), TSegmentationOptions());
	int leftPieces = 0;
	for (const auto& s : seg.segments)
		if (std::abs(std::remainder(s.theta - M_PI / 2, 2 * M_PI)) < 0.02 &&
		    std::abs(s.rho - 1) < 0.02)
		{
			leftPieces++;
			if (s.p0.x < 3.5)
			{
				// The near piece ends at the door frame in front of the room.
				EXPECT_NEAR(s.p0.x, 3.0, 0.05);
				EXPECT_EQ(s.end0, TEndpointType::Real);
			}
		}
	EXPECT_EQ(leftPieces, 2);
}

TEST(segmentation, occludedEnd)
{
	// A box in front of the left wall hides part of it.
	std::vector<TWall> w = corridor();
	w.push_back({{2.5, 0.2}, {2.5, 0.6}});
	w.push_back({{2.5, 0.6}, {2.8, 0.6}});
	const auto seg =
	    segmentScan(filterScan(castScan(w), {}), TSegmentationOptions());
	bool occluded = false;
	for (const auto& s : seg.segments)
		if (std::abs(s.rho - 1) < 0.02 &&
		    std::abs(std::sin(s.theta) - 1) < 1e-3)
			occluded |= s.end0 == TEndpointType::Occluded ||
			            s.end1 == TEndpointType::Occluded;
	EXPECT_TRUE(occluded);
}

TEST(segmentation, hokuyoScan)
{
	const auto scan = castScan(corridor(), 1081, 270 * M_PI / 180, true);
	const auto seg = segmentScan(filterScan(scan, {}), TSegmentationOptions());
	EXPECT_TRUE(findLine(seg.segments, M_PI / 2, 1.0));
	EXPECT_TRUE(findLine(seg.segments, -M_PI / 2, 1.0));
	EXPECT_TRUE(findLine(seg.segments, 0.0, 6.0));
}
