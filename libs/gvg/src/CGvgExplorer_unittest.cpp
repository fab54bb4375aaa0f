#include <gtest/gtest.h>
#include <gvgmap/gvg/CGvgExplorer.h>
#include <mrpt/poses/CPose3D.h>

#include <cmath>

using namespace gvgmap::gvg;
using mrpt::math::TPoint2D;

namespace
{
/** The local GVG of a straight corridor along the world x axis (y = 0),
 * seen from a robot pose: pieces of 0.25 m from x - 2 to x + 6. */
TLocalGvg corridorGvg(double x, double y, double phi)
{
	TLocalGvg g;
	const double c = std::cos(phi), s = std::sin(phi);
	auto toRobot = [&](double wx, double wy) {
		return TPoint2D(
		    c * (wx - x) + s * (wy - y), -s * (wx - x) + c * (wy - y));
	};
	for (double t = std::floor(x) - 2; t < x + 6; t += 0.25)
		g.edges.push_back({toRobot(t, 0), toRobot(t + 0.25, 0)});
	return g;
}
}  // namespace

TEST(CGvgExplorer, controlLawConvergesToTheBisectorWithBoundedOvershoot)
{
	const TExplorerOptions o;
	for (const auto& [y0, phi0] :
	     {std::pair{0.8, 0.5}, {-0.6, -0.3}, {0.4, -0.4}})
	{
		double x = 0, y = y0, phi = phi0, maxOvershoot = 0;
		for (int k = 0; k < 400; k++)  // 40 s at 10 Hz
		{
			const auto L = corridorGvg(x, y, phi);
			const auto t = gvgTarget(L, -phi, o.lookahead, {});
			ASSERT_TRUE(t);
			double v, w;
			steerTowards(*t, o, v, w);
			x += v * std::cos(phi) * 0.1;
			y += v * std::sin(phi) * 0.1;
			phi += w * 0.1;
			if (y * y0 < 0)
				maxOvershoot = std::max(maxOvershoot, std::abs(y));
		}
		EXPECT_GT(x, 10.0) << "it must make progress along the corridor";
		EXPECT_LT(std::abs(y), 0.02) << "from y0 = " << y0;
		EXPECT_LT(std::abs(phi), 0.02);
		EXPECT_LT(maxOvershoot, 0.1 * std::abs(y0)) << "from y0 = " << y0;
	}
}

TEST(CGvgExplorer, targetFollowsTheRequestedBranchAtAFork)
{
	// A fork 1 m ahead: one branch to the left (+y), one to the right.
	TLocalGvg g;
	g.edges.push_back({{-1, 0}, {1, 0}});
	g.edges.push_back({{1, 0}, {1, 2}});
	g.edges.push_back({{1, 0}, {1, -2}});
	auto left = gvgTarget(g, M_PI / 2, 1.5, {});
	auto right = gvgTarget(g, -M_PI / 2, 1.5, {});
	ASSERT_TRUE(left && right);
	EXPECT_NEAR(left->x, 1.0, 1e-9);
	EXPECT_NEAR(left->y, 0.5, 1e-9);
	EXPECT_NEAR(right->y, -0.5, 1e-9);
	// A meet-point ahead stops the target on it.
	auto stop = gvgTarget(g, M_PI / 2, 1.5, {{1.1, 0.05}});
	ASSERT_TRUE(stop);
	EXPECT_NEAR(stop->x, 1.0, 1e-9);
	EXPECT_NEAR(stop->y, 0.0, 1e-9);
	// Rotation in place when the target is behind.
	const TExplorerOptions o;
	double v, w;
	steerTowards({-1, 0.2}, o, v, w);
	EXPECT_EQ(v, 0.0);
	EXPECT_GT(w, 0.0);
}

namespace
{
/** Points every 2 cm along a segment (robot frame). */
void addWall(std::vector<TPoint2D>& pts, const TPoint2D& a, const TPoint2D& b)
{
	const double len = (b - a).norm();
	for (double t = 0; t <= len; t += 0.02)
		pts.push_back(a + (b - a) * (t / len));
}
}  // namespace

TEST(CGvgExplorer, safeSpeedStopsBeforeWhatTheArcApproaches)
{
	// A wall 1 m ahead across the way, and one 0.3 m to the left along it.
	std::vector<TPoint2D> pts;
	addWall(pts, {1.0, -1.0}, {1.0, 1.0});
	const double r = 0.25;
	// Straight on: the footprint (r + 3 cm) reaches the wall after 0.72 m,
	// minus 5 cm, 2 cm steps.
	EXPECT_NEAR(safeSpeed(pts, 0.5, 0, r), 0.67, 0.021);
	// Along a wall beside it that it does not approach: free.
	std::vector<TPoint2D> side;
	addWall(side, {-1.0, 0.3}, {3.0, 0.3});
	EXPECT_DOUBLE_EQ(safeSpeed(side, 0.5, 0, r), 1.0);
	// Turning left into that wall: stopped early.
	EXPECT_LT(safeSpeed(side, 0.5, 1.0, r), 0.2);
}

TEST(CGvgExplorer, escapeHeadingIsTheGradientAscentOfAPinnedRobot)
{
	const double r = 0.25, step = 0.2;
	// Nothing near: no escape.
	EXPECT_FALSE(escapeHeading({}, r, step));
	// Between two chair legs ahead-left and ahead-right (0.3 m) and a wall
	// 0.55 m to the right (the furniture map's trap): away from the legs,
	// towards the free space behind and to the right.
	std::vector<TPoint2D> pts = {{0.2, 0.22}, {0.2, -0.22}};
	addWall(pts, {-2.0, -0.55}, {2.0, -0.55});
	const auto h = escapeHeading(pts, r, step);
	ASSERT_TRUE(h);
	EXPECT_GT(std::abs(*h), mrpt::DEG2RAD(100.0)) << *h;  // not forwards
	// The move is free for the footprint and gains clearance.
	auto clearance = [&](const TPoint2D& c)
	{
		double m = 1e9;
		for (const auto& p : pts)
			m = std::min(m, (p - c).norm());
		return m;
	};
	const TPoint2D to(step * std::cos(*h), step * std::sin(*h));
	EXPECT_GT(clearance(to), clearance({0, 0}) + 0.02);
	// Walled in on every side at 0.3 m: nowhere to go.
	std::vector<TPoint2D> box;
	addWall(box, {-0.3, -0.3}, {0.3, -0.3});
	addWall(box, {0.3, -0.3}, {0.3, 0.3});
	addWall(box, {0.3, 0.3}, {-0.3, 0.3});
	addWall(box, {-0.3, 0.3}, {-0.3, -0.3});
	EXPECT_FALSE(escapeHeading(box, r, step));
}

TEST(CGvgExplorer, scanSeesBeyondOnlyThroughItsBeams)
{
	for (const bool rightToLeft : {true, false})
	{
		// 181 beams over 180 deg, the sensor 0.2 m ahead of the robot; 2 m
		// returns to the right, 0.5 m to the left.
		mrpt::obs::CObservation2DRangeScan scan;
		scan.aperture = M_PI;
		scan.rightToLeft = rightToLeft;
		scan.sensorPose = mrpt::poses::CPose3D(0.2, 0, 0, 0, 0, 0);
		scan.resizeScan(181);
		for (size_t i = 0; i < 181; i++)
		{
			const bool left = rightToLeft ? i > 90 : i < 90;
			scan.setScanRange(i, left ? 0.5f : 2.0f);
			scan.setScanRangeValidity(i, true);
		}
		const mrpt::poses::CPose2D robot(1.0, 2.0, M_PI / 2);  // facing +y
		auto at = [&](double bearingDeg, double range)
		{
			// A point `range` from the sensor at `bearingDeg` (robot frame).
			const double b = mrpt::DEG2RAD(bearingDeg);
			double x, y;
			robot.composePoint(
			    0.2 + range * std::cos(b), range * std::sin(b), x, y);
			return TPoint2D(x, y);
		};
		const std::string o = rightToLeft ? "right to left" : "left to right";
		EXPECT_TRUE(scanSeesBeyond(scan, robot, at(-45, 1.0), 0.1)) << o;
		// Nearer than the return plus the margin, or beyond it.
		EXPECT_FALSE(scanSeesBeyond(scan, robot, at(-45, 1.95), 0.1)) << o;
		EXPECT_FALSE(scanSeesBeyond(scan, robot, at(-45, 2.5), 0.1)) << o;
		// To the left the beams stop at 0.5 m.
		EXPECT_FALSE(scanSeesBeyond(scan, robot, at(45, 1.0), 0.1)) << o;
		EXPECT_TRUE(scanSeesBeyond(scan, robot, at(45, 0.3), 0.1)) << o;
		// Behind the sensor: out of view.
		EXPECT_FALSE(scanSeesBeyond(scan, robot, at(180, 0.5), 0.1)) << o;
		// A beam that returns nothing tells nothing.
		scan.setScanRangeValidity(rightToLeft ? 45 : 135, false);
		EXPECT_FALSE(scanSeesBeyond(scan, robot, at(-45, 1.0), 0.1)) << o;
	}
}
