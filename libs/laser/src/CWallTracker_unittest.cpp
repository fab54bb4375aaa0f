#include <gtest/gtest.h>
#include <gvgmap/laser/CWallTracker.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/poses/CPose2D.h>
#include <syntheticSegments.h>

#include <cmath>
#include <random>

using gvgmap::laser::CWallTracker;
using gvgmap::laser::TEndpointType;
using gvgmap::laser::TLineSegment;
using gvgmap::test::makeSegment;
using mrpt::math::TPoint2D;
using mrpt::poses::CPose2D;

namespace
{

/** A straight corridor along the world x axis, walls at y = +-width/2 (and
 * optional lateral shifts), seen by a robot at `pose` from 0.3 m to 8 m
 * ahead along the corridor. Index 0: left wall, 1: right wall. */
std::vector<TLineSegment> corridorScan(
    const CPose2D& pose, double width = 2.0, bool withLeft = true,
    bool withRight = true, double shiftLeft = 0, double shiftRight = 0,
    double sigmaRho = 0.005)
{
	std::vector<TLineSegment> segs;
	auto local = [&](double gx, double gy)
	{
		double lx, ly;
		pose.inverseComposePoint(gx, gy, lx, ly);
		return TPoint2D(lx, ly);
	};
	const double x0 = pose.x() + 0.3, x1 = pose.x() + 8.0;
	const double yl = 0.5 * width + shiftLeft, yr = -0.5 * width + shiftRight;
	if (withLeft)
		segs.push_back(makeSegment(
		    local(x0, yl), local(x1, yl), TEndpointType::Open,
		    TEndpointType::Open, sigmaRho));
	if (withRight)
		segs.push_back(makeSegment(
		    local(x0, yr), local(x1, yr), TEndpointType::Open,
		    TEndpointType::Open, sigmaRho));
	return segs;
}
}  // namespace

TEST(CWallTracker, firstUpdateGivesCorridorModel)
{
	// Robot 0.3 m left of the bisector, yawed +10 deg w.r.t. the corridor:
	// the corridor heading in the robot frame is -10 deg.
	const CPose2D pose(0, 0.3, mrpt::DEG2RAD(10.0));
	auto segs = corridorScan(pose);
	// Distractors: a short parallel piece and a perpendicular wall ahead.
	segs.push_back(makeSegment({2.0, 0.5}, {2.5, 0.5}));
	segs.push_back(makeSegment({7.0, -1.5}, {7.0, 1.5}));

	CWallTracker wt;
	EXPECT_FALSE(wt.estimate().valid);
	EXPECT_TRUE(wt.update(segs));
	const auto& e = wt.estimate();
	ASSERT_TRUE(e.valid);
	EXPECT_NEAR(e.width, 2.0, 1e-3);
	EXPECT_NEAR(e.offset, 0.3, 1e-3);
	EXPECT_NEAR(e.heading, mrpt::DEG2RAD(-10.0), 1e-3);
	EXPECT_EQ(e.wall1, 0);
	EXPECT_EQ(e.wall2, 1);
	EXPECT_EQ(e.scansTracked, 1u);
	// Covariance from the segments: positive variances.
	EXPECT_GT(e.cov(0, 0), 0.0);
	EXPECT_GT(e.cov(1, 1), 0.0);
	EXPECT_GT(e.cov(2, 2), 0.0);
}

TEST(CWallTracker, robotRightOfBisectorHasNegativeOffset)
{
	const CPose2D pose(0, -0.4, mrpt::DEG2RAD(-5.0));
	CWallTracker wt;
	ASSERT_TRUE(wt.update(corridorScan(pose, 2.5)));
	EXPECT_NEAR(wt.estimate().width, 2.5, 1e-3);
	EXPECT_NEAR(wt.estimate().offset, -0.4, 1e-3);
	EXPECT_NEAR(wt.estimate().heading, mrpt::DEG2RAD(5.0), 1e-3);
}

TEST(CWallTracker, predictionMatchesTheGeometry)
{
	const CPose2D pose(0, 0.3, mrpt::DEG2RAD(10.0));
	CWallTracker wt;
	ASSERT_TRUE(wt.update(corridorScan(pose)));
	const CPose2D inc(0.5, 0.2, mrpt::DEG2RAD(7.0));
	const double var0 = wt.estimate().cov(1, 1);
	wt.predict(inc);
	const CPose2D next = pose + inc;
	EXPECT_NEAR(wt.estimate().width, 2.0, 1e-3);
	EXPECT_NEAR(wt.estimate().offset, next.y(), 1e-3);
	EXPECT_NEAR(wt.estimate().heading, -next.phi(), 1e-3);
	// Motion adds process noise.
	EXPECT_GT(wt.estimate().cov(1, 1), var0);
}

TEST(CWallTracker, drivesFiveMetresWithExactOdometry)
{
	CWallTracker wt;
	// A weaving path: y = 0.3 sin(0.8 x), the robot heading along it.
	auto poseAt = [](double x)
	{
		const double y = 0.3 * std::sin(0.8 * x);
		const double yaw = std::atan(0.24 * std::cos(0.8 * x));
		return CPose2D(x, y, yaw);
	};
	CPose2D prev = poseAt(0);
	ASSERT_TRUE(wt.update(corridorScan(prev)));
	double maxErr = 0, maxHeadingErr = 0;
	for (int k = 1; k <= 50; k++)
	{
		const CPose2D cur = poseAt(0.1 * k);
		wt.predict(cur - prev);
		EXPECT_TRUE(wt.update(corridorScan(cur)));
		const auto& e = wt.estimate();
		ASSERT_TRUE(e.valid);
		maxErr = std::max(maxErr, std::abs(e.offset - cur.y()));
		maxErr = std::max(maxErr, std::abs(e.width - 2.0));
		maxHeadingErr =
		    std::max(maxHeadingErr, std::abs(e.heading + cur.phi()));
		prev = cur;
	}
	EXPECT_LT(maxErr, 0.02);
	EXPECT_LT(maxHeadingErr, mrpt::DEG2RAD(0.5));
	EXPECT_EQ(wt.estimate().scansTracked, 51u);
	EXPECT_EQ(wt.consecutiveRejections(), 0);
}

TEST(CWallTracker, filteredOffsetIsSmootherThanRawMeasurements)
{
	CWallTracker wt;
	std::mt19937 rng(42);
	std::uniform_real_distribution<double> noise(-0.03, 0.03);
	const double y = 0.3, yaw = mrpt::DEG2RAD(3.0);
	double sumRaw = 0, sumFilt = 0;
	int n = 0, accepted = 0;
	CPose2D prev(0, y, yaw);
	for (int k = 0; k < 100; k++)
	{
		const CPose2D cur(0.1 * k, y, yaw);
		if (k > 0)
			wt.predict(cur - prev);
		prev = cur;
		// +-3 cm on the rho of each wall (a lateral shift of the wall).
		const auto segs =
		    corridorScan(cur, 2.0, true, true, noise(rng), noise(rng), 0.02);
		accepted += wt.update(segs);
		ASSERT_TRUE(wt.estimate().valid);
		if (k < 10)
			continue;  // burn-in
		ASSERT_EQ(wt.lastMeasurementWalls(), 2);
		const double raw = wt.lastMeasurement()(1, 0) - y;
		const double filt = wt.estimate().offset - y;
		sumRaw += raw * raw;
		sumFilt += filt * filt;
		n++;
	}
	const double stdRaw = std::sqrt(sumRaw / n),
	             stdFilt = std::sqrt(sumFilt / n);
	EXPECT_GT(stdRaw, 0.005);
	EXPECT_LT(stdFilt / stdRaw, 0.7);
	EXPECT_EQ(accepted, 100);
}

TEST(CWallTracker, doorLeafOutlierDoesNotMoveTheEstimate)
{
	CWallTracker wt;
	CPose2D prev(0, 0.2, 0);
	ASSERT_TRUE(wt.update(corridorScan(prev)));
	for (int k = 1; k <= 10; k++)
	{
		const CPose2D cur(0.1 * k, 0.2, 0);
		wt.predict(cur - prev);
		wt.update(corridorScan(cur));
		prev = cur;
	}
	const auto before = wt.estimate();
	// Next scan: the left wall replaced by an open door leaf, 1.2 m long,
	// hinged on the wall and at 45 deg into the corridor.
	const CPose2D cur(1.1, 0.2, 0);
	wt.predict(cur - prev);
	auto segs = corridorScan(cur, 2.0, false, true);
	const double c45 = std::cos(M_PI / 4);
	segs.push_back(makeSegment(
	    {1.5, 0.8}, {1.5 + 1.2 * c45, 0.8 - 1.2 * c45}, TEndpointType::Real,
	    TEndpointType::Open));
	wt.update(segs);
	const auto& e = wt.estimate();
	ASSERT_TRUE(e.valid);
	EXPECT_EQ(e.wall1, -1);
	EXPECT_EQ(e.wall2, 0);
	EXPECT_LT(std::abs(e.offset - before.offset), 0.05);
	EXPECT_LT(std::abs(e.width - before.width), 0.05);
	EXPECT_NEAR(e.offset, 0.2, 0.01);
}

TEST(CWallTracker, parallelOutlierIsGatedOut)
{
	CWallTracker wt;
	CPose2D prev(0, 0.0, 0);
	ASSERT_TRUE(wt.update(corridorScan(prev)));
	for (int k = 1; k <= 10; k++)
	{
		const CPose2D cur(0.1 * k, 0.0, 0);
		wt.predict(cur - prev);
		wt.update(corridorScan(cur));
		prev = cur;
	}
	const auto before = wt.estimate();
	const CPose2D cur(1.1, 0.0, 0);
	wt.predict(cur - prev);
	// A long cabinet front 0.5 m in front of the left wall hides it.
	const auto segs = corridorScan(cur, 2.0, true, true, -0.5, 0.0);
	wt.update(segs);
	const auto& e = wt.estimate();
	EXPECT_EQ(e.wall1, -1);  // the cabinet is not the wall
	EXPECT_EQ(e.wall2, 1);
	EXPECT_LT(std::abs(e.offset - before.offset), 0.02);
	EXPECT_NEAR(e.width, 2.0, 0.02);
}

TEST(CWallTracker, doorGapKeepsEstimateFromTheRightWall)
{
	CWallTracker wt;
	auto poseAt = [](int k) { return CPose2D(0.1 * k, 0.1 + 0.01 * k, 0.0); };
	CPose2D prev = poseAt(0);
	ASSERT_TRUE(wt.update(corridorScan(prev)));
	for (int k = 1; k <= 13; k++)
	{
		const CPose2D cur = poseAt(k);
		const double wBefore = wt.estimate().width;
		wt.predict(cur - prev);
		prev = cur;
		const bool gap = k >= 11;  // no left wall for 3 scans
		EXPECT_TRUE(wt.update(corridorScan(cur, 2.0, !gap, true)));
		const auto& e = wt.estimate();
		ASSERT_TRUE(e.valid);
		EXPECT_NEAR(e.offset, cur.y(), 0.02);
		if (gap)
		{
			EXPECT_EQ(e.wall1, -1);
			EXPECT_EQ(e.wall2, 0);
			EXPECT_EQ(wt.lastMeasurementWalls(), 1);
			// The tracked width is assumed, not re-estimated.
			EXPECT_DOUBLE_EQ(e.width, wBefore);
		}
	}
	EXPECT_EQ(wt.estimate().scansTracked, 14u);
	// The left wall comes back.
	const CPose2D cur = poseAt(14);
	wt.predict(cur - prev);
	EXPECT_TRUE(wt.update(corridorScan(cur)));
	EXPECT_EQ(wt.estimate().wall1, 0);
	EXPECT_NEAR(wt.estimate().width, 2.0, 0.01);
}

TEST(CWallTracker, reinitialisesAfterConsecutiveRejections)
{
	CWallTracker wt;
	ASSERT_EQ(wt.options.max_rejections, 5);
	const CPose2D pose(0, 0, 0);
	ASSERT_TRUE(wt.update(corridorScan(pose)));
	for (int k = 0; k < 3; k++)
		wt.update(corridorScan(pose));
	// The corridor suddenly is 3 m wide: 5 rejections, then re-init.
	for (int k = 1; k <= 5; k++)
	{
		EXPECT_FALSE(wt.update(corridorScan(pose, 3.0)));
		EXPECT_EQ(wt.consecutiveRejections(), k);
		EXPECT_NEAR(wt.estimate().width, 2.0, 1e-3);
		EXPECT_TRUE(wt.estimate().valid);
	}
	EXPECT_TRUE(wt.update(corridorScan(pose, 3.0)));
	EXPECT_EQ(wt.consecutiveRejections(), 0);
	EXPECT_NEAR(wt.estimate().width, 3.0, 1e-3);
	EXPECT_EQ(wt.estimate().scansTracked, 1u);
}

TEST(CWallTracker, needsBothWallsToStartAndDropsWithoutWalls)
{
	CWallTracker wt;
	EXPECT_FALSE(wt.update(corridorScan(CPose2D(), 2.0, true, false)));
	EXPECT_FALSE(wt.estimate().valid);
	ASSERT_TRUE(wt.update(corridorScan(CPose2D())));
	const std::vector<TLineSegment> none;
	for (int k = 0; k < wt.options.max_scans_without_walls; k++)
	{
		EXPECT_FALSE(wt.update(none));
		EXPECT_TRUE(wt.estimate().valid);
	}
	EXPECT_FALSE(wt.update(none));
	EXPECT_FALSE(wt.estimate().valid);
	EXPECT_EQ(wt.estimate().scansTracked, 0u);
	wt.reset();
	EXPECT_FALSE(wt.estimate().valid);
	EXPECT_TRUE(wt.update(corridorScan(CPose2D())));
}

TEST(CWallTracker, headingIsFoldedToTheForwardHalfPlane)
{
	CWallTracker wt;
	CPose2D pose(0, 0.3, mrpt::DEG2RAD(80.0));
	ASSERT_TRUE(wt.update(corridorScan(pose)));
	EXPECT_NEAR(wt.estimate().heading, mrpt::DEG2RAD(-80.0), 1e-3);
	// Turning 20 deg more: the bisector is now 100 deg to the right, i.e.
	// 80 deg to the left when folded; left and right swap, offset flips.
	const CPose2D inc(0, 0, mrpt::DEG2RAD(20.0));
	wt.predict(inc);
	EXPECT_NEAR(wt.estimate().heading, mrpt::DEG2RAD(80.0), 1e-3);
	EXPECT_NEAR(wt.estimate().offset, -0.3, 1e-3);
	// A scan from there (walls seen sideways) is consistent with it.
	std::vector<TLineSegment> segs;
	const CPose2D p2 = pose + inc;
	auto local = [&](double gx, double gy)
	{
		double lx, ly;
		p2.inverseComposePoint(gx, gy, lx, ly);
		return TPoint2D(lx, ly);
	};
	segs.push_back(makeSegment(local(-6, 1), local(-0.5, 1)));
	segs.push_back(makeSegment(local(-6, -1), local(-0.5, -1)));
	EXPECT_TRUE(wt.update(segs));
	EXPECT_NEAR(wt.estimate().heading, mrpt::DEG2RAD(80.0), 1e-3);
	EXPECT_NEAR(wt.estimate().offset, -0.3, 1e-3);
	EXPECT_NEAR(wt.estimate().width, 2.0, 1e-3);
	EXPECT_EQ(wt.estimate().wall1, 1);  // world y = -1 is now on the left
}

TEST(CWallTracker, wallLineConversion)
{
	using gvgmap::laser::wallLineFromSegment;
	// A wall 1.5 m to the right, running at +20 deg.
	const double a = mrpt::DEG2RAD(20.0);
	const TPoint2D n(-std::sin(a), std::cos(a));
	const TPoint2D p0 = n * -1.5, d(std::cos(a), std::sin(a));
	const auto s = makeSegment(p0, p0 + d * 4.0);
	const auto L = wallLineFromSegment(s, 0.0);
	EXPECT_NEAR(L.alpha, a, 1e-9);
	EXPECT_NEAR(L.c, -1.5, 1e-9);
	// Folding against a reference 180 deg away flips direction and sign.
	const auto Lb = wallLineFromSegment(s, M_PI);
	EXPECT_NEAR(Lb.alpha, a + M_PI, 1e-9);
	EXPECT_NEAR(Lb.c, 1.5, 1e-9);
	EXPECT_NEAR(
	    gvgmap::laser::foldDirection(mrpt::DEG2RAD(170.0), 0.0),
	    mrpt::DEG2RAD(-10.0), 1e-12);
}

TEST(CWallTracker, optionsRoundTripAndValidation)
{
	CWallTracker::TOptions o;
	o.max_parallel_angle = mrpt::DEG2RAD(12.0);
	o.gate_chi2 = 7.0;
	o.max_rejections = 3;
	mrpt::config::CConfigFileMemory saved;
	o.saveToConfigFile(saved, "wall");
	// Through the ini text, as a user would read it.
	std::string txt;
	saved.getContent(txt);
	mrpt::config::CConfigFileMemory cfg(txt);
	EXPECT_NEAR(
	    cfg.read_double("wall", "max_parallel_angle_deg", 0), 12.0, 1e-9);
	CWallTracker::TOptions o2;
	o2.loadFromConfigFile(cfg, "wall");
	EXPECT_NEAR(o2.max_parallel_angle, mrpt::DEG2RAD(12.0), 1e-12);
	EXPECT_DOUBLE_EQ(o2.gate_chi2, 7.0);
	EXPECT_EQ(o2.max_rejections, 3);
	EXPECT_DOUBLE_EQ(o2.min_wall_length, 1.0);

	cfg.write("wall", "min_wall_length", -1.0);
	CWallTracker::TOptions o3;
	EXPECT_ANY_THROW(o3.loadFromConfigFile(cfg, "wall"));
}
