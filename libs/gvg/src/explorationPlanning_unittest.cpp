#include <gtest/gtest.h>
#include <gvgmap/gvg/explorationPlanning.h>

using namespace gvgmap::gvg;

namespace
{
/** A chain of nodes 0 - 1 - 2 - ... joined by edges of the given lengths;
 * every exit explored (each node: exit 0 west, exit 1 east). */
TGvgGraph chain(const std::vector<double>& lengths)
{
	TGvgGraph g;
	for (size_t i = 0; i <= lengths.size(); i++)
	{
		TMeetPoint n;
		n.id = static_cast<uint32_t>(i);
		n.exits.resize(2);
		n.exits[0].bearing = M_PI;
		n.exits[1].bearing = 0;
		n.exits[0].explored = n.exits[1].explored = true;
		g.nodes.push_back(n);
	}
	for (size_t i = 0; i < lengths.size(); i++)
	{
		TGvgEdge e;
		e.id = static_cast<uint32_t>(i);
		e.from = static_cast<uint32_t>(i);
		e.to = static_cast<uint32_t>(i + 1);
		e.length = lengths[i];
		g.edges.push_back(e);
		g.nodes[i].exits[1].edge = static_cast<int32_t>(i);
		g.nodes[i + 1].exits[0].edge = static_cast<int32_t>(i);
	}
	return g;
}
}  // namespace

TEST(explorationPlanning, nearestExitByBearing)
{
	TMeetPoint n;
	for (double b : {0.0, M_PI / 2, M_PI})
	{
		TExit e;
		e.bearing = b;
		n.exits.push_back(e);
	}
	EXPECT_EQ(nearestExit(n, 0.3), 0);
	EXPECT_EQ(nearestExit(n, 1.2), 1);
	EXPECT_EQ(nearestExit(n, -3.0), 2);  // wraps around pi
	EXPECT_EQ(nearestExit(TMeetPoint(), 0.0), -1);
}

TEST(explorationPlanning, nextExitIsTheNearestByPathLength)
{
	// 0 -5- 1 -1- 2 -1- 3 ; unexplored exits on node 3 and on node 0's
	// west side (seen from node 1: 0 is 5 m away, 3 is 2 m away).
	TGvgGraph g = chain({5, 1, 1});
	g.nodes[3].exits[1].explored = false;
	g.nodes[0].exits[0].explored = false;
	auto p = planNextExit(g, 1);
	ASSERT_TRUE(p);
	EXPECT_EQ(p->goal, 3u);
	EXPECT_EQ(p->goalExit, 1);
	EXPECT_DOUBLE_EQ(p->length, 2.0);
	ASSERT_EQ(p->path.size(), 2u);
	EXPECT_EQ(p->path[0], (std::pair<uint32_t, int>(1, 1)));  // leave 1 east
	EXPECT_EQ(p->path[1], (std::pair<uint32_t, int>(2, 1)));  // then 2 east

	// Node 3's exit given up (the robot failed to take it): node 0's.
	p = planNextExit(g, 1, {}, {{3u, 1}});
	ASSERT_TRUE(p);
	EXPECT_EQ(p->goal, 0u);
	EXPECT_DOUBLE_EQ(p->length, 5.0);
	// ... and the edge 0-1 given up too: nothing reachable.
	EXPECT_FALSE(planNextExit(g, 1, {0u}, {{3u, 1}}));

	// An unexplored exit here: no travel.
	p = planNextExit(g, 0);
	ASSERT_TRUE(p);
	EXPECT_EQ(p->goal, 0u);
	EXPECT_TRUE(p->path.empty());

	// Everything explored: exploration is complete.
	g.nodes[3].exits[1].explored = true;
	g.nodes[0].exits[0].explored = true;
	EXPECT_FALSE(planNextExit(g, 2));
	EXPECT_EQ(g.countUnexploredExits(), 0u);
	// Unreachable unexplored exits (no edge leads there) are not planned.
	TMeetPoint lonely;
	lonely.id = 4;
	lonely.exits.resize(1);
	g.nodes.push_back(lonely);
	EXPECT_FALSE(planNextExit(g, 2));
	EXPECT_TRUE(planNextExit(g, 4));
}

TEST(explorationPlanning, anEdgeNoExitRecordsStillJoinsItsNodes)
{
	// 0 -1- 1 -1- 2, unexplored exit on 0. Node 1's west exit records a
	// later edge (1 -> 3, a dead end west of it) instead of edge 0: from 2,
	// the way to 0 goes on through 1's west exit all the same.
	TGvgGraph g = chain({1, 1});
	g.nodes[0].exits[0].explored = false;
	for (auto& n : g.nodes)
		n.pose = {static_cast<double>(n.id), 0, 0};
	TMeetPoint dead;
	dead.id = 3;
	dead.pose = {1.0, -2.0, 0};
	dead.exits.resize(1);
	dead.exits[0].explored = true;
	g.nodes.push_back(dead);
	TGvgEdge e;
	e.id = 2;
	e.from = 1;
	e.to = 3;
	e.length = 2;
	g.edges.push_back(e);
	g.nodes[1].exits[0].edge = 2;
	dead.exits[0].edge = 2;
	// Edge 0's path leaves node 1 westwards (polyline in node 0's frame).
	g.edges[0].polyline = {{0, 0}, {0.5, 0}, {1, 0}};
	const auto p = planNextExit(g, 2);
	ASSERT_TRUE(p);
	EXPECT_EQ(p->goal, 0u);
	EXPECT_DOUBLE_EQ(p->length, 2.0);
	ASSERT_EQ(p->path.size(), 2u);
	EXPECT_EQ(p->path[0], (std::pair<uint32_t, int>(2, 0)));  // 2 west
	EXPECT_EQ(p->path[1], (std::pair<uint32_t, int>(1, 0)));  // 1 west
	EXPECT_EQ(exitOfEdge(g, 1, 0), 0);
	EXPECT_EQ(exitOfEdge(g, 1, 1), 1);
}
