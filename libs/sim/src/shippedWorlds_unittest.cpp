/* The exact GVG of every shipped world (share/gvgmap/worlds) against values
 * derived by hand from the geometry (robot radius 0.3 m). Corridors are
 * 2 m wide: a dead end lies 1 m before its end wall; a T vertex is shifted
 * 0.25 m from the corridor axis towards the branch (equidistant to the
 * opposite wall and the two corners of the branch: y + 1 = sqrt(1 + (1 -
 * y)^2) gives y = 0.25); a symmetric crossing is one degree-4 vertex. */
#include <gtest/gtest.h>
#include <gvgmap/sim/groundTruthGvg.h>
#include <gvgmap/sim/worldLoader.h>

#include <map>

using namespace gvgmap::sim;

namespace
{
TTrueGvg truthOf(const std::string& name)
{
	return computeGroundTruthGvg(loadWorld(
	    std::string(GVGMAP_SOURCE_DIR) + "/share/gvgmap/worlds/" + name +
	    ".yaml"));
}
std::map<uint32_t, int> degrees(const TTrueGvg& g)
{
	std::map<uint32_t, int> d;
	for (const auto& m : g.meetPoints)
		d[m.degree]++;
	return d;
}
/** Asserts a meet-point of this degree within tol of (x, y). */
void expectPoint(
    const TTrueGvg& g, uint32_t degree, double x, double y, double tol = 0.02)
{
	for (const auto& m : g.meetPoints)
		if (m.degree == degree &&
		    std::hypot(m.position.x - x, m.position.y - y) < tol)
			return;
	ADD_FAILURE() << "no degree-" << degree << " meet-point at (" << x << ", "
	              << y << ")";
}
}  // namespace

TEST(shippedWorlds, straightLTurnDeadEnd)
{
	auto g = truthOf("straight");
	EXPECT_EQ(degrees(g), (std::map<uint32_t, int>{{1, 2}}));
	EXPECT_EQ(g.edges.size(), 1u);
	expectPoint(g, 1, 1, 0);
	expectPoint(g, 1, 19, 0);

	g = truthOf("l_turn");  // an L turn is no meet-point
	EXPECT_EQ(degrees(g), (std::map<uint32_t, int>{{1, 2}}));
	EXPECT_EQ(g.edges.size(), 1u);
	expectPoint(g, 1, 1, 0);
	expectPoint(g, 1, 11, 11);

	// The cupboard face (x = 12) closes the corridor for the robot: the
	// dead end is 1 m before it, nothing beyond is reachable.
	g = truthOf("dead_end");
	EXPECT_EQ(degrees(g), (std::map<uint32_t, int>{{1, 2}}));
	EXPECT_EQ(g.edges.size(), 1u);
	expectPoint(g, 1, 1, 0);
	expectPoint(g, 1, 11, 0, 0.1);
	for (const auto& m : g.meetPoints)
		EXPECT_LT(m.position.x, 12.0);
}

TEST(shippedWorlds, tJunctionAndCrossing)
{
	auto g = truthOf("t_junction");
	EXPECT_EQ(degrees(g), (std::map<uint32_t, int>{{1, 3}, {3, 1}}));
	EXPECT_EQ(g.edges.size(), 3u);
	expectPoint(g, 3, 0, 0.25, 0.005);
	expectPoint(g, 1, -9, 0);
	expectPoint(g, 1, 9, 0);
	expectPoint(g, 1, 0, 9);

	g = truthOf("crossing");
	EXPECT_EQ(degrees(g), (std::map<uint32_t, int>{{1, 4}, {4, 1}}));
	EXPECT_EQ(g.edges.size(), 4u);
	expectPoint(g, 4, 0, 0, 0.005);
}

TEST(shippedWorlds, obstacleSplitsOrBends)
{
	// Box 0.8 x 0.8 at (12, 0) in a 3 m corridor: the GVG forks 1.5 m before
	// its faces (x = 10.1 and 13.9) and passes on both sides; the column
	// 0.2 m from the north wall only bends the edge.
	const auto g = truthOf("obstacle");
	EXPECT_EQ(degrees(g), (std::map<uint32_t, int>{{1, 2}, {3, 2}}));
	EXPECT_EQ(g.edges.size(), 4u);
	expectPoint(g, 3, 10.1, 0);
	expectPoint(g, 3, 13.9, 0);
	expectPoint(g, 1, 1.5, 0);
	expectPoint(g, 1, 22.5, 0);
}

TEST(shippedWorlds, loopAndGrid)
{
	// Ring with a stub south of the bottom corridor (x 9-11) and one east of
	// the right corridor (y 5-7): two T's, joined twice.
	auto g = truthOf("loop");
	EXPECT_EQ(degrees(g), (std::map<uint32_t, int>{{1, 2}, {3, 2}}));
	EXPECT_EQ(g.edges.size(), 4u);
	expectPoint(g, 3, 10, 0.75);
	expectPoint(g, 3, 19.25, 6);
	expectPoint(g, 1, 10, -5);
	expectPoint(g, 1, 25, 6);

	// 3 x 3 crossings every 10 m, 4 m stubs beyond: 9 degree-4, 12 dead
	// ends, 12 edges between crossings + 12 stubs.
	g = truthOf("grid3x3");
	EXPECT_EQ(degrees(g), (std::map<uint32_t, int>{{1, 12}, {4, 9}}));
	EXPECT_EQ(g.edges.size(), 24u);
	for (double x : {0.0, 10.0, 20.0})
		for (double y : {0.0, 10.0, 20.0})
			expectPoint(g, 4, x, y, 0.005);
	expectPoint(g, 1, -4, 0);
	expectPoint(g, 1, 20, 24);
}

TEST(shippedWorlds, officeAndHallway)
{
	// Corridor y in [-1, 1]; rooms every 6 m on both sides, doors 0.9 m wide
	// at x0 + 2 .. x0 + 2.9 (x0 = 0.5 + 6k); rooms 1 (south) and 3 (south)
	// closed. Doors facing each other: crossings at x0 + 2.45 on the axis
	// (k = 0, 2, 4); single doors: T's (k = 1, 3); each open room ends in
	// one open-space meet-point; the corridor ends are dead ends.
	const auto g = truthOf("office");
	size_t junctions = 0, rooms = 0, corridorEnds = 0;
	for (const auto& m : g.meetPoints)
	{
		if (m.degree >= 3)
		{
			junctions++;
			EXPECT_NEAR(m.position.y, 0.0, 0.3);
		}
		else if (m.degree == 1 && std::abs(m.position.y) > 2)
			rooms++;
		else if (m.degree == 1)
			corridorEnds++;
	}
	EXPECT_EQ(junctions, 5u);
	EXPECT_EQ(rooms, 8u);
	EXPECT_EQ(corridorEnds, 2u);
	for (int k : {0, 2, 4})
		expectPoint(g, 4, 0.5 + 6 * k + 2.45, 0, 0.01);

	// The hallway: the three corridor dead ends and open space in the hall.
	const auto h = truthOf("hallway");
	size_t ends = 0, open = 0;
	for (const auto& m : h.meetPoints)
	{
		if (m.degree == 1 && m.clearance < 1.5)
			ends++;
		if (m.type == "open_space")
			open++;
	}
	EXPECT_EQ(ends, 3u);
	EXPECT_GE(open, 1u);
}
