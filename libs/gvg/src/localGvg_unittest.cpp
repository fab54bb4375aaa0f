#include <gtest/gtest.h>
#include <gvgmap/gvg/localGvg.h>
#include <gvgmap/laser/scanFilter.h>
#include <syntheticScan.h>

#include <cmath>

using namespace gvgmap;
using gvgmap::test::TWall;
using mrpt::math::TPoint2D;

namespace
{
gvg::TLocalGvg localGvgOf(const std::vector<TWall>& w, double noise = 0)
{
	const auto scan = test::castScan(w, 361, M_PI, true, {}, noise);
	const auto f = laser::filterScan(scan, {});
	const auto s = laser::segmentScan(f, {});
	return gvg::computeLocalGvg(f, s, gvg::TLocalGvgOptions());
}

double nearestExit(const gvg::TLocalMeetPoint& mp, double bearing)
{
	double best = 10;
	for (double b : mp.exitBearings)
		best = std::min(best, std::abs(std::remainder(b - bearing, 2 * M_PI)));
	return best;
}
}  // namespace

// Robot at the origin looking +x in a 2 m corridor (y in [-1,1]).
TEST(localGvg, straightCorridorHasNoMeetPoint)
{
	const auto g = localGvgOf({{{-2, 1}, {9, 1}}, {{-2, -1}, {9, -1}}});
	EXPECT_EQ(g.meetPoints.size(), 0u);
	EXPECT_GT(g.edges.size(), 0u);
}

TEST(localGvg, tJunctionLeft)
{
	// Branch to the left at x in [4,6], 2 m wide, going up to y = 8.
	const auto g = localGvgOf(
	    {{{-2, 1}, {4, 1}},
	     {{6, 1}, {9, 1}},
	     {{-2, -1}, {9, -1}},
	     {{4, 1}, {4, 8}},
	     {{6, 1}, {6, 8}}});
	ASSERT_EQ(g.meetPoints.size(), 1u);
	const auto& mp = g.meetPoints[0];
	// Equidistant to the right wall and both branch corners:
	// 1 + (1 - y)^2 = (1 + y)^2 -> (5, 0.25), clearance 1.25.
	EXPECT_NEAR(mp.position.x, 5.0, 0.1);
	EXPECT_NEAR(mp.position.y, 0.25, 0.05);
	EXPECT_NEAR(mp.clearance, 1.25, 0.05);
	EXPECT_EQ(mp.degree(), 3u);
	EXPECT_LT(nearestExit(mp, M_PI / 2), 0.2);
	EXPECT_LT(nearestExit(mp, 0), 0.3);  // branches curve near the corners
	EXPECT_LT(nearestExit(mp, M_PI), 0.3);
}

TEST(localGvg, crossingIsOneDegreeFourMeetPoint)
{
	const auto g = localGvgOf(
	    {{{-2, 1}, {4, 1}},
	     {{6, 1}, {9, 1}},
	     {{-2, -1}, {4, -1}},
	     {{6, -1}, {9, -1}},
	     {{4, 1}, {4, 8}},
	     {{6, 1}, {6, 8}},
	     {{4, -1}, {4, -8}},
	     {{6, -1}, {6, -8}}});
	ASSERT_EQ(g.meetPoints.size(), 1u);
	EXPECT_EQ(g.meetPoints[0].degree(), 4u);
	// Its Voronoi vertices (two, unless perfectly symmetric) are one.
	EXPECT_EQ(g.meetPoints[0].vertices.size(), 1u);
	EXPECT_NEAR(g.meetPoints[0].position.x, 5.0, 0.3);
	EXPECT_NEAR(g.meetPoints[0].position.y, 0.0, 0.3);
}

TEST(localGvg, lTurnIsNotAMeetPoint)
{
	// Corridor turning left at x = 5: outer walls y=-1 up to x=6, x=6 up.
	const auto g = localGvgOf(
	    {{{-2, 1}, {4, 1}},
	     {{4, 1}, {4, 8}},
	     {{-2, -1}, {6, -1}},
	     {{6, -1}, {6, 8}}});
	EXPECT_EQ(g.meetPoints.size(), 0u);
}

TEST(localGvg, deadEnd)
{
	const auto g =
	    localGvgOf({{{-2, 1}, {5, 1}}, {{-2, -1}, {5, -1}}, {{5, -1}, {5, 1}}});
	EXPECT_EQ(g.meetPoints.size(), 0u);
	ASSERT_EQ(g.deadEnds.size(), 1u);
	EXPECT_NEAR(g.deadEnds[0].position.x, 4.0, 0.15);
	EXPECT_NEAR(g.deadEnds[0].position.y, 0.0, 0.1);
}

TEST(localGvg, doorIntoRoomIsAMeetPoint)
{
	// 0.9 m door at x in [3.55, 4.45] on the left wall, 4x4 m room behind.
	const auto g = localGvgOf(
	    {{{-2, 1}, {3.55, 1}},
	     {{4.45, 1}, {9, 1}},
	     {{-2, -1}, {9, -1}},
	     {{2, 1.1}, {3.55, 1.1}},
	     {{4.45, 1.1}, {6, 1.1}},
	     {{2, 1.1}, {2, 5.1}},
	     {{6, 1.1}, {6, 5.1}},
	     {{2, 5.1}, {6, 5.1}}});
	ASSERT_GE(g.meetPoints.size(), 1u);
	const auto& mp = g.meetPoints[0];
	EXPECT_NEAR(mp.position.x, 4.0, 0.15);
	EXPECT_LT(mp.position.y, 0.5);
	EXPECT_LT(nearestExit(mp, M_PI / 2), 0.3);
}

TEST(localGvg, noisyTJunctionStillOneMeetPoint)
{
	const auto g = localGvgOf(
	    {{{-2, 1}, {4, 1}},
	     {{6, 1}, {9, 1}},
	     {{-2, -1}, {9, -1}},
	     {{4, 1}, {4, 8}},
	     {{6, 1}, {6, 8}}},
	    0.01);
	ASSERT_EQ(g.meetPoints.size(), 1u);
	EXPECT_NEAR(g.meetPoints[0].position.x, 5.0, 0.15);
	EXPECT_NEAR(g.meetPoints[0].position.y, 0.25, 0.1);
}

// 3 m corridor, 0.8 m box 5 m ahead (x in [4.6, 5.4]): a fork at x = 3.1
// with two branches through the 1.1 m passages, both open (out of sight).
TEST(localGvg, boxInCorridorForksIntoTwoPassages)
{
	gvg::TLocalGvgOptions o;
	o.min_clearance = 0.35;
	const std::vector<TWall> w = {
	    {{-3, 1.5}, {15, 1.5}},    {{-3, -1.5}, {15, -1.5}},
	    {{4.6, -0.4}, {4.6, 0.4}}, {{4.6, 0.4}, {5.4, 0.4}},
	    {{5.4, 0.4}, {5.4, -0.4}}, {{5.4, -0.4}, {4.6, -0.4}}};
	const auto scan = test::castScan(w, 361, M_PI, true, {}, 0);
	const auto f = laser::filterScan(scan, {});
	const auto s = laser::segmentScan(f, {});
	const auto g = gvg::computeLocalGvg(f, s, o);
	ASSERT_EQ(g.meetPoints.size(), 1u);
	EXPECT_NEAR(g.meetPoints[0].position.x, 3.1, 0.15);
	const auto& mp = g.meetPoints[0];
	ASSERT_EQ(mp.degree(), 3u);
	EXPECT_EQ(g.deadEnds.size(), 0u);
	EXPECT_LT(nearestExit(mp, M_PI), 0.1);
	// The passage branches start at +-45 deg (bisector of wall and box
	// front) and bend forward round the box corners; both lead out of sight.
	int left = 0, right = 0;
	for (size_t i = 0; i < mp.exitBearings.size(); i++)
	{
		const double b = mp.exitBearings[i];
		if (std::abs(b) > M_PI / 2)
			continue;
		EXPECT_GT(std::abs(b), 0.3);
		EXPECT_LT(std::abs(b), M_PI / 4 + 0.1);
		EXPECT_TRUE(mp.exitOpen[i]);
		(b > 0 ? left : right)++;
	}
	EXPECT_EQ(left, 1);
	EXPECT_EQ(right, 1);
}

namespace
{
// A 2 m corridor with 1 m branches to the left (x in [4, 5]) and to the
// right 0.65 m further on (x in [4.65, 5.65]): two T junctions.
gvg::TLocalGvg offsetDoors()
{
	return localGvgOf(
	    {{{-2, 1}, {4, 1}},
	     {{5, 1}, {9, 1}},
	     {{-2, -1}, {4.65, -1}},
	     {{5.65, -1}, {9, -1}},
	     {{4, 1}, {4, 8}},
	     {{5, 1}, {5, 8}},
	     {{4.65, -1}, {4.65, -8}},
	     {{5.65, -1}, {5.65, -8}}});
}
}  // namespace

TEST(localGvg, offsetDoorsAreOneMeetPointWithTwoVertices)
{
	// Merged into one meet-point of degree 4 that keeps both vertices.
	const auto g = offsetDoors();
	ASSERT_EQ(g.meetPoints.size(), 1u);
	const auto& mp = g.meetPoints[0];
	EXPECT_EQ(mp.degree(), 4u);
	ASSERT_EQ(mp.vertices.size(), 2u);
	auto v = mp.vertices;
	if (v[0].x > v[1].x)
		std::swap(v[0], v[1]);
	// Each near its branch's centre line, a little towards the far wall
	// (measured: (4.45, 0.08) and (5.09, -0.08)).
	EXPECT_NEAR(v[0].x, 4.5, 0.1);
	EXPECT_NEAR(v[1].x, 5.15, 0.1);
	EXPECT_NEAR(v[0].y, 0.08, 0.1);
	EXPECT_NEAR(v[1].y, -0.08, 0.1);
	EXPECT_GT((v[1] - v[0]).norm(), 0.4);  // a pair for the explorer
}

TEST(localGvg, offsetDoorsSplitIntoTwoTJunctions)
{
	const auto g = offsetDoors();
	ASSERT_EQ(g.meetPoints.size(), 1u);
	EXPECT_FALSE(gvg::isOffsetPair(g.meetPoints[0], 0));  // off
	EXPECT_FALSE(gvg::isOffsetPair(g.meetPoints[0], 0.8));
	ASSERT_TRUE(gvg::isOffsetPair(g.meetPoints[0], 0.4));
	auto two = gvg::splitOffsetPair(g.meetPoints[0]);
	if (two[0].position.x > two[1].position.x)
		std::swap(two[0], two[1]);
	// West: the corridor west, the branch to the left, the way east to the
	// other; east: the branch to the right, the corridor east, the way west.
	const auto& w = two[0];
	const auto& e = two[1];
	ASSERT_EQ(w.degree(), 3u);
	ASSERT_EQ(e.degree(), 3u);
	EXPECT_NEAR(w.position.x, 4.5, 0.1);
	EXPECT_NEAR(e.position.x, 5.15, 0.1);
	// (bearings re-taken from each vertex to where the branches crossed
	// the merged one's circle: within 0.4 rad)
	EXPECT_LT(nearestExit(w, M_PI), 0.4);
	EXPECT_LT(nearestExit(w, M_PI / 2), 0.5);
	EXPECT_LT(nearestExit(w, 0), 0.4);
	EXPECT_LT(nearestExit(e, -M_PI / 2), 0.5);
	EXPECT_LT(nearestExit(e, 0), 0.4);
	EXPECT_LT(nearestExit(e, M_PI), 0.4);
}

// A Hokuyo-like 270 deg scanner (1081 beams, either beam order) beside a
// branch going left: the junction lies at bearing ~80 deg, more than half a
// turn from the first beam (-135 deg). Such points were taken for out of
// sight (TFilteredScan::freeRangeAt wrapped bearings to +-180 deg from
// beam 0), so the junction was not seen at all.
TEST(localGvg, wideScannerSeesJunctionsBeyondHalfATurnFromItsFirstBeam)
{
	const std::vector<TWall> walls = {
	    {{-6, 1}, {-0.8, 1}},
	    {{1.2, 1}, {6, 1}},
	    {{-6, -1}, {6, -1}},
	    {{-0.8, 1}, {-0.8, 8}},
	    {{1.2, 1}, {1.2, 8}}};
	for (const bool rightToLeft : {true, false})
	{
		const auto scan =
		    test::castScan(walls, 1081, 1.5 * M_PI, rightToLeft, {}, 0);
		const auto f = laser::filterScan(scan, {});
		EXPECT_NEAR(f.freeRangeAt(M_PI / 2 + 0.1), 8.0, 0.05);  // x = -0.8
		EXPECT_NEAR(f.freeRangeAt(-3 * M_PI / 4 + 0.05), std::sqrt(2.0), 0.1);
		EXPECT_EQ(f.freeRangeAt(M_PI), 0.0);  // behind: out of the field
		const auto g = gvg::computeLocalGvg(
		    f, laser::segmentScan(f, {}), gvg::TLocalGvgOptions());
		ASSERT_EQ(g.meetPoints.size(), 1u) << "rightToLeft " << rightToLeft;
		const auto& mp = g.meetPoints[0];
		EXPECT_NEAR(mp.position.x, 0.2, 0.1);
		EXPECT_NEAR(mp.position.y, 0.25, 0.05);
		EXPECT_LT(nearestExit(mp, M_PI / 2), 0.2);
	}
}
