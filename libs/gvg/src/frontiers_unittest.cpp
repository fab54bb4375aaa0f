#include <gtest/gtest.h>
#include <gvgmap/gvg/frontiers.h>
#include <syntheticScan.h>

#include <cmath>

using namespace gvgmap;
using gvgmap::test::TWall;
using mrpt::math::TPoint2D;
using mrpt::math::TPose2D;

namespace
{
// The scan seen from `robot` (world frame) in the world `walls`.
mrpt::obs::CObservation2DRangeScan scanFrom(
    const std::vector<TWall>& walls, const TPose2D& robot)
{
	return test::castScan(test::wallsInRobotFrame(walls, robot));
}

void lookRound(
    gvg::COpenSpaceMapper& m, const std::vector<TWall>& walls,
    const TPoint2D& p)
{
	for (int k = 0; k < 4; k++)
	{
		const TPose2D pose(p.x, p.y, k * M_PI / 2);
		m.insertScan(scanFrom(walls, pose), pose);
	}
}

// Room [0,6]x[0,5]; its east wall has a 1 m door (y in [2,3]) into a room
// [6,12]x[0,5] that is never looked into.
std::vector<TWall> twoRooms()
{
	return {{{0, 0}, {12, 0}}, {{12, 0}, {12, 5}}, {{12, 5}, {0, 5}},
	        {{0, 5}, {0, 0}},  {{6, 0}, {6, 2}},   {{6, 3}, {6, 5}}};
}
}  // namespace

TEST(frontiers, theDoorIntoTheUnseenRoom)
{
	const auto walls = twoRooms();
	gvg::COpenSpaceMapper m;
	// Looks round from the west part only: the door is seen from afar, the
	// other room's inside only through it, up to the laser's 10 m.
	lookRound(m, walls, {1.5, 2.5});
	const gvg::TFrontierOptions o;
	const auto f = gvg::nearestFrontier(m, {1.5, 2.5}, o, 0.4, {});
	ASSERT_TRUE(f);
	// The frontier is in the second room (seen through the door), the goal
	// in sight of it, and the path starts at the robot.
	EXPECT_GT(f->frontier.x, 6.0);
	EXPECT_LT((f->path.back() - f->frontier).norm(), o.goal_distance + 0.1);
	EXPECT_LT((f->path.front() - TPoint2D(1.5, 2.5)).norm(), 0.15);
	EXPECT_GT(f->length, 4.0);
	// Every path point keeps the clearance from the walls.
	for (const auto& p : f->path)
	{
		EXPECT_GT(p.y, 0.3);
		EXPECT_LT(p.y, 4.7);
		if (std::abs(p.x - 6) < 0.3)
			EXPECT_NEAR(p.y, 2.5, 0.2);
	}
	EXPECT_TRUE(gvg::isFrontierNear(m, f->frontier, 0.3, 0.4));
	// Forgotten: the next one is elsewhere (the edge of the view cone
	// through the door), still in the unseen room.
	const auto g = gvg::nearestFrontier(m, {1.5, 2.5}, o, 0.4, {f->frontier});
	ASSERT_TRUE(g);
	EXPECT_GT((g->frontier - f->frontier).norm(), o.forget_radius);
	EXPECT_GT(g->frontier.x, 6.0);
}

TEST(frontiers, noneOnceEverythingIsSeen)
{
	const auto walls = twoRooms();
	gvg::COpenSpaceMapper m;
	for (const TPoint2D p :
	     {TPoint2D(1.5, 2.5), TPoint2D(4.5, 2.5), TPoint2D(7.5, 2.5),
	      TPoint2D(10.5, 2.5), TPoint2D(3, 1), TPoint2D(9, 4)})
		lookRound(m, walls, p);
	const auto f =
	    gvg::nearestFrontier(m, {1.5, 2.5}, gvg::TFrontierOptions(), 0.4, {});
	EXPECT_FALSE(f) << "frontier at " << f->frontier.x << ", " << f->frontier.y;
	EXPECT_FALSE(gvg::isFrontierNear(m, {6.5, 2.5}, 0.5, 0.4));
}

TEST(frontiers, notThroughAGapTheRobotCannotPass)
{
	// A 2 m corridor closed at x = 8 by a wall with a 0.3 m slot: the far
	// side is seen through it but cannot be reached.
	const std::vector<TWall> walls = {
	    {{0, -1}, {14, -1}}, {{0, 1}, {14, 1}},     {{0, -1}, {0, 1}},
	    {{14, -1}, {14, 1}}, {{8, -1}, {8, -0.15}}, {{8, 0.15}, {8, 1}}};
	gvg::COpenSpaceMapper m;
	for (double x = 1; x <= 6; x += 0.5)
		lookRound(m, walls, {x, 0});
	const auto f =
	    gvg::nearestFrontier(m, {3, 0}, gvg::TFrontierOptions(), 0.4, {});
	EXPECT_FALSE(f) << "frontier at " << f->frontier.x << ", " << f->frontier.y
	                << " goal " << f->path.back().x << ", " << f->path.back().y;
}

TEST(frontiers, outOfAPocketOverAnyFreeCell)
{
	// A room [0,6]x[0,5] with a 0.6 m wide, 3 m deep pocket off its north
	// wall (x in [2.7, 3.3]): its cells are less clear than a path needs
	// (the grid's walls are a cell thick). From 2 m inside it, the usual
	// rule (half the clearance within 1 m of the robot) finds no way back
	// into the room; any free cell within 4 m does.
	const std::vector<TWall> walls = {
	    {{0, 0}, {6, 0}},     {{6, 0}, {6, 5}},    {{6, 5}, {3.3, 5}},
	    {{2.7, 5}, {0, 5}},   {{0, 5}, {0, 0}},    {{2.7, 5}, {2.7, 8}},
	    {{3.3, 5}, {3.3, 8}}, {{2.7, 8}, {3.3, 8}}};
	gvg::COpenSpaceMapper m;
	for (const TPoint2D p :
	     {TPoint2D(1.5, 2.5), TPoint2D(4.5, 2.5), TPoint2D(3, 4.5),
	      TPoint2D(3, 6), TPoint2D(3, 7)})
		lookRound(m, walls, p);
	const gvg::TFrontierOptions o;
	const TPoint2D robot(3, 7), room(3, 2.5);
	EXPECT_FALSE(gvg::pathTo(m, robot, room, o, 0.4));
	const auto p = gvg::pathTo(m, robot, room, o, 0.4, {4.0, 0.0});
	ASSERT_TRUE(p);
	EXPECT_LT((p->path.back() - room).norm(), 0.35);
	// Straight down the pocket, inside it.
	for (const auto& q : p->path)
		if (q.y > 5)
			EXPECT_NEAR(q.x, 3.0, 0.2);
	EXPECT_NEAR(p->length, 4.5, 0.5);
}

TEST(frontiers, backTheWayTheRobotCame)
{
	// The same room with a 6 m deep pocket: from 5 m inside it no rule near
	// the robot finds the way out; over the cells the robot drove through
	// (down the pocket's axis) there is one.
	const std::vector<TWall> walls = {
	    {{0, 0}, {6, 0}},      {{6, 0}, {6, 5}},      {{6, 5}, {3.3, 5}},
	    {{2.7, 5}, {0, 5}},    {{0, 5}, {0, 0}},      {{2.7, 5}, {2.7, 11}},
	    {{3.3, 5}, {3.3, 11}}, {{2.7, 11}, {3.3, 11}}};
	gvg::COpenSpaceMapper m;
	for (const TPoint2D p :
	     {TPoint2D(1.5, 2.5), TPoint2D(4.5, 2.5), TPoint2D(3, 4.5),
	      TPoint2D(3, 6), TPoint2D(3, 8), TPoint2D(3, 10)})
		lookRound(m, walls, p);
	const gvg::TFrontierOptions o;
	const TPoint2D robot(3, 10), room(3, 2.5);
	EXPECT_FALSE(gvg::pathTo(m, robot, room, o, 0.4, {4.0, 0.0}));
	std::vector<mrpt::math::TPose2D> driven;
	for (double y = 3; y <= 10; y += 0.05)
		driven.emplace_back(3, y, -M_PI / 2);
	const auto p = gvg::pathTo(m, robot, room, o, 0.4, {4.0, 0.0, &driven});
	ASSERT_TRUE(p);
	EXPECT_LT((p->path.back() - room).norm(), 0.35);
	for (const auto& q : p->path)
		if (q.y > 5)
			EXPECT_NEAR(q.x, 3.0, 0.2);
	EXPECT_NEAR(p->length, 7.5, 0.5);
}
