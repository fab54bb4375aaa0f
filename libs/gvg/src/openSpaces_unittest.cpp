#include <gtest/gtest.h>
#include <gvgmap/gvg/openSpaces.h>
#include <mrpt/poses/CPose2D.h>
#include <syntheticScan.h>

#include <algorithm>
#include <cmath>

using namespace gvgmap;
using gvgmap::test::TWall;
using mrpt::math::TPoint2D;
using mrpt::math::TPose2D;

namespace
{
// A 12 x 10 m hall [0,12]x[0,10] with a 2 m corridor leaving east
// (y in [4,6], x up to 22) and, optionally, a 1 x 1 m pillar in its middle.
std::vector<TWall> hall(bool pillar)
{
	std::vector<TWall> w = {{{0, 0}, {12, 0}},   {{12, 0}, {12, 4}},
	                        {{12, 4}, {22, 4}},  {{22, 4}, {22, 6}},
	                        {{22, 6}, {12, 6}},  {{12, 6}, {12, 10}},
	                        {{12, 10}, {0, 10}}, {{0, 10}, {0, 0}}};
	if (pillar)
		for (const auto& b : test::box(5.5, 4.5, 6.5, 5.5))
			w.push_back(b);
	return w;
}

// The scan seen from `robot` (world frame) in the world `walls`.
mrpt::obs::CObservation2DRangeScan scanFrom(
    const std::vector<TWall>& walls, const TPose2D& robot)
{
	return test::castScan(test::wallsInRobotFrame(walls, robot));
}

gvg::TMeetPoint node(uint32_t id, double x, double y, laser::TMeetPointType t)
{
	gvg::TMeetPoint n;
	n.id = id;
	n.type = t;
	n.pose = {x, y, 0.3};
	n.mapPose = n.pose;
	return n;
}

// Looks round (four headings) from each place.
gvg::COpenSpaceMapper lookRound(
    const std::vector<TWall>& walls, const std::vector<TPoint2D>& places)
{
	gvg::COpenSpaceMapper m;
	for (const auto& p : places)
		for (int k = 0; k < 4; k++)
		{
			const TPose2D pose(p.x, p.y, k * M_PI / 2);
			EXPECT_TRUE(m.insertScan(scanFrom(walls, pose), pose));
		}
	return m;
}

TPoint2D toWorld(const gvg::TGvgGraph& g, uint32_t anchor, const TPoint2D& p)
{
	TPoint2D w;
	mrpt::poses::CPose2D(g.nodes[anchor].pose).composePoint(p.x, p.y, w.x, w.y);
	return w;
}
}  // namespace

TEST(openSpaces, hallIsCutAtTheCorridorMouth)
{
	const auto walls = hall(false);
	const auto m = lookRound(walls, {{6, 5}, {16, 5}});
	gvg::TGvgGraph g;
	g.nodes = {
	    node(0, 6, 5, laser::TMeetPointType::OpenSpace),
	    node(1, 6, 2, laser::TMeetPointType::OpenSpace),
	    node(2, 17, 5, laser::TMeetPointType::OpenSpace),  // in the corridor
	    node(3, 4, 5, laser::TMeetPointType::Crossing)};
	m.recordOpenSpaces(g, 2.0);

	ASSERT_EQ(g.openSpaces.size(), 1u);
	const auto& os = g.openSpaces[0];
	EXPECT_EQ(os.nodes, (std::vector<uint32_t>{0, 1}));
	EXPECT_EQ(g.nodes[0].openSpace, 0);
	EXPECT_EQ(g.nodes[1].openSpace, 0);
	EXPECT_EQ(g.nodes[2].openSpace, -1);  // no 4 m disc fits there
	EXPECT_EQ(g.nodes[3].openSpace, -1);  // not an open space node
	// 120 m^2 minus the rounded corners (4 x 0.86 m^2) and the wall cells.
	EXPECT_GT(os.area, 110.0);
	EXPECT_LT(os.area, 118.0);
	EXPECT_TRUE(os.holes.empty());
	double minX = 1e9, maxX = -1e9, minY = 1e9, maxY = -1e9;
	for (const auto& q : os.outline)
	{
		const TPoint2D p = toWorld(g, os.anchor, q);
		minX = std::min(minX, p.x);
		maxX = std::max(maxX, p.x);
		minY = std::min(minY, p.y);
		maxY = std::max(maxY, p.y);
	}
	EXPECT_NEAR(minX, 0.0, 0.25);
	EXPECT_NEAR(minY, 0.0, 0.25);
	EXPECT_NEAR(maxY, 10.0, 0.25);
	// The corridor (to x = 22) is not part of it: a disc bulges into its
	// 2 m mouth by 2 - sqrt(3) = 0.27 m at most.
	EXPECT_GT(maxX, 11.8);
	EXPECT_LT(maxX, 12.4);
}

TEST(openSpaces, pillarIsAHole)
{
	const auto walls = hall(true);
	const auto m = lookRound(walls, {{3, 5}, {9, 5}, {6, 2}, {6, 8}});
	gvg::TGvgGraph g;
	g.nodes = {
	    node(0, 3, 5, laser::TMeetPointType::OpenSpace),
	    node(1, 9, 5, laser::TMeetPointType::OpenSpace)};
	m.recordOpenSpaces(g, 2.0);
	ASSERT_EQ(g.openSpaces.size(), 1u);
	const auto& os = g.openSpaces[0];
	EXPECT_EQ(os.nodes.size(), 2u);
	ASSERT_EQ(os.holes.size(), 1u);
	// The hole is the pillar, grown by the wall cells.
	double minX = 1e9, maxX = -1e9;
	for (const auto& q : os.holes[0])
	{
		const TPoint2D p = toWorld(g, os.anchor, q);
		minX = std::min(minX, p.x);
		maxX = std::max(maxX, p.x);
	}
	EXPECT_NEAR(minX, 5.5, 0.25);
	EXPECT_NEAR(maxX, 6.5, 0.25);
	EXPECT_GT(os.area, 108.0);
	EXPECT_LT(os.area, 117.0);
}

TEST(openSpaces, scansAreInsertedAfterMotionOnly)
{
	const auto walls = hall(false);
	gvg::COpenSpaceMapper m;
	EXPECT_TRUE(m.insertScan(scanFrom(walls, {6, 5, 0}), {6, 5, 0}));
	EXPECT_FALSE(m.insertScan(scanFrom(walls, {6.1, 5, 0}), {6.1, 5, 0}));
	EXPECT_TRUE(m.insertScan(scanFrom(walls, {6.4, 5, 0}), {6.4, 5, 0}));
	EXPECT_TRUE(
	    m.insertScan(scanFrom(walls, {6.4, 5, 0.3}), {6.4, 5, 0.3}));  // 17 deg
	EXPECT_EQ(m.insertedScans(), 3u);
}

TEST(openSpaces, nothingInsertedNoOpenSpace)
{
	gvg::TGvgGraph g;
	g.nodes = {node(0, 0, 0, laser::TMeetPointType::OpenSpace)};
	g.nodes[0].openSpace = 4;
	gvg::COpenSpaceMapper().recordOpenSpaces(g, 2.0);
	EXPECT_TRUE(g.openSpaces.empty());
	EXPECT_EQ(g.nodes[0].openSpace, -1);
}

TEST(openSpaces, seenFreeRaysStopAtWallsAndTheUnseen)
{
	// Seen from the middle of the hall only, beams used up to 10 m: along
	// y = 5 the corridor is seen free to x = 16, unseen beyond.
	const auto m = lookRound(hall(false), {{6, 5}});
	const TPoint2D c(6, 5);
	EXPECT_TRUE(m.seenFreeRay(c, 0.0, 0.5, 5.5));  // to x = 11.5
	EXPECT_TRUE(m.seenFreeRay(c, 0.0, 0.5, 9.5));
	EXPECT_FALSE(m.seenFreeRay(c, 0.0, 0.5, 10.5));
	EXPECT_FALSE(m.seenFreeRay(c, M_PI, 0.5, 6.5));  // the west wall, x = 0
	EXPECT_TRUE(m.seenFreeRay(c, M_PI, 0.5, 5.5));
	EXPECT_FALSE(m.seenFreeRay(c, M_PI / 2, 0.5, 5.2));  // the north wall
	// Diagonal: the corner (12, 10) is 7.8 m away.
	EXPECT_TRUE(m.seenFreeRay(c, std::atan2(5, 6), 0.5, 7.0));
	EXPECT_FALSE(m.seenFreeRay(c, std::atan2(5, 6), 0.5, 8.2));
}

TEST(openSpaces, seenFreeBandsNeedTheirWidth)
{
	const auto m = lookRound(hall(false), {{6, 5}});
	// Into the 2 m wide corridor (x = 12.5 to 15.5) on its axis: a band as
	// wide as the robot is free, one wider than the corridor is not.
	EXPECT_TRUE(m.seenFreeBand({6, 5}, 0.0, 6.5, 9.5, 0.25));
	EXPECT_FALSE(m.seenFreeBand({6, 5}, 0.0, 6.5, 9.5, 1.2));
	// 0.3 m off the south wall the ray is free, a 0.8 m band is not.
	EXPECT_TRUE(m.seenFreeRay({2, 0.3}, 0.0, 0, 8));
	EXPECT_FALSE(m.seenFreeBand({2, 0.3}, 0.0, 0, 8, 0.4));
	EXPECT_TRUE(m.seenFreeBand({2, 0.6}, 0.0, 0, 8, 0.4));
}

TEST(openSpaces, closedWayTellsANicheFromASideCorridor)
{
	// A corridor 2 m wide along x (y in [-1, 1]) with, on its north side, a
	// niche 1 m wide and 0.4 m deep at x = 5 and a side corridor 2 m wide
	// at x = 10 going north 8 m. Looked at from along the corridor.
	const std::vector<TWall> w = {
	    {{0, -1}, {20, -1}},    {{0, 1}, {4.5, 1}},
	    {{4.5, 1}, {4.5, 1.4}}, {{4.5, 1.4}, {5.5, 1.4}},
	    {{5.5, 1.4}, {5.5, 1}}, {{5.5, 1}, {9, 1}},
	    {{9, 1}, {9, 9}},       {{11, 9}, {11, 1}},
	    {{11, 1}, {20, 1}},     {{9, 9}, {11, 9}},
	    {{0, -1}, {0, 1}},      {{20, -1}, {20, 1}}};
	const auto m = lookRound(w, {{2, 0}, {5, 0}, {8, 0}, {10, 0}, {12, 0}});
	const double fan = 30 * M_PI / 180;
	// The niche's back wall closes every ray within 2 m.
	EXPECT_TRUE(m.closedWay({5, 0}, M_PI / 2, fan, 2.0));
	// The side corridor goes on: the rays along it meet nothing.
	EXPECT_FALSE(m.closedWay({10, 0}, M_PI / 2, fan, 2.0));
	// Along the corridor, the end wall is 10 m away.
	EXPECT_FALSE(m.closedWay({10, 0}, 0, fan, 2.0));
	// South, the wall 1 m away closes it.
	EXPECT_TRUE(m.closedWay({10, 0}, -M_PI / 2, fan, 2.0));
	// Unseen space does not close a way: nothing was seen beyond x = 20.
	EXPECT_FALSE(m.closedWay({30, 0}, 0, fan, 2.0));
	EXPECT_TRUE(m.isOccupied(5, 1.4));
	EXPECT_FALSE(m.isOccupied(5, 0));
}
