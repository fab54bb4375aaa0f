/* Ground-truth GVG of worlds built from wall polylines. Corridors are 2 m
 * wide and closed at their ends; every expected value is derived by hand in
 * the comment of its test. Useful closed forms:
 *  - closed corridor end: dead end 1 m from the end wall, clearance 1;
 *  - T (stem meeting a straight wall): vertex on the stem axis, 0.25 m past
 *    the stem mouth into the cross corridor, equidistant to the far wall
 *    and the two mouth corners: 1 - y = sqrt(1 + (1 + y)^2), clearance 1.25;
 *  - crossing: the centre, sqrt(2) from the four corners;
 *  - L turn: vertex on the outer-corner diagonal, 4 - 2 sqrt(2) = 1.1716 m
 *    from both outer walls, equidistant to them and the inner corner;
 *  - arc of the parabola focus (0, 2) / directrix y = 0 from x = 0 to a
 *    (the GVG round a convex corner): w sqrt(1 + w^2) + asinh(w), w = a/2:
 *    1.0402 for a = 1 (to a T vertex), 0.8515 for a = 2 sqrt(2) - 2 (to an
 *    L vertex). */
#include <gtest/gtest.h>
#include <gvgmap/sim/freeSpace.h>
#include <gvgmap/sim/groundTruthGvg.h>
#include <gvgmap/topo/textIo.h>
#include <mrpt/config/CConfigFileMemory.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace gvgmap::sim;
using mrpt::math::TPoint2D;

namespace
{
using TPolyline = std::vector<TPoint2D>;

// Walls along each polyline; closed ones get their closing wall.
TWorld worldOf(const std::vector<TPolyline>& closed)
{
	TWorld w;
	w.name = "test";
	for (const auto& pl : closed)
		for (size_t i = 0; i < pl.size(); i++)
		{
			TWallSegment s;
			s.a = pl[i];
			s.b = pl[(i + 1) % pl.size()];
			s.source = "wall";
			w.walls.push_back(s);
		}
	w.updateBounds();
	return w;
}
TPolyline rect(double x0, double y0, double x1, double y1)
{
	return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

const TTrueMeetPoint* nearest(const TTrueGvg& g, const TPoint2D& p)
{
	const TTrueMeetPoint* best = nullptr;
	for (const auto& m : g.meetPoints)
		if (!best || (m.position - p).norm() < (best->position - p).norm())
			best = &m;
	return best;
}

// The meet-point within tol of p has this degree and type.
void expectMeetPoint(
    const TTrueGvg& g, const TPoint2D& p, uint32_t degree,
    const std::string& type, double tol = 0.05)
{
	const auto* m = nearest(g, p);
	ASSERT_NE(m, nullptr);
	EXPECT_NEAR(m->position.x, p.x, tol) << "near " << p.asString();
	EXPECT_NEAR(m->position.y, p.y, tol) << "near " << p.asString();
	EXPECT_EQ(m->degree, degree) << "at " << m->position.asString();
	EXPECT_EQ(m->type, type) << "at " << m->position.asString();
}

size_t countDegree(const TTrueGvg& g, uint32_t d)
{
	size_t n = 0;
	for (const auto& m : g.meetPoints)
		n += m.degree == d ? 1 : 0;
	return n;
}

const TTrueEdge* edgeBetween(const TTrueGvg& g, uint32_t a, uint32_t b)
{
	for (const auto& e : g.edges)
		if ((e.from == a && e.to == b) || (e.from == b && e.to == a))
			return &e;
	return nullptr;
}

// Structural invariants of any result.
void checkConsistent(const TTrueGvg& g)
{
	std::vector<uint32_t> deg(g.meetPoints.size(), 0);
	for (size_t i = 0; i < g.meetPoints.size(); i++)
		EXPECT_EQ(g.meetPoints[i].id, i);
	for (size_t i = 0; i < g.edges.size(); i++)
	{
		const auto& e = g.edges[i];
		EXPECT_EQ(e.id, i);
		ASSERT_LT(e.to, g.meetPoints.size());
		EXPECT_LE(e.from, e.to);
		deg[e.from]++;
		deg[e.to]++;
		ASSERT_GE(e.polyline.size(), 2u);
		EXPECT_NEAR(
		    (e.polyline.front() - g.meetPoints[e.from].position).norm(), 0,
		    1e-9);
		EXPECT_NEAR(
		    (e.polyline.back() - g.meetPoints[e.to].position).norm(), 0, 1e-9);
		EXPECT_GE(e.min_clearance, 0.3 - 1e-6);
	}
	for (size_t i = 0; i < g.meetPoints.size(); i++)
		EXPECT_EQ(g.meetPoints[i].degree, deg[i]) << "meet-point " << i;
}

const double kArcT = 0.5 * std::sqrt(1.25) + std::asinh(0.5);  // 1.0402
const double kArcL = []
{
	const double w = std::sqrt(2.0) - 1;
	return w * std::sqrt(1 + w * w) + std::asinh(w);
}();                                             // 0.8515
const double kLVertex = 4 - 2 * std::sqrt(2.0);  // 1.1716
}  // namespace

// 16 x 2 m, closed: dead ends at (1,0) and (15,0), one straight edge of 14 m.
TEST(groundTruthGvg, straightClosedCorridor)
{
	const auto g = computeGroundTruthGvg(worldOf({rect(0, -1, 16, 1)}));
	checkConsistent(g);
	ASSERT_EQ(g.meetPoints.size(), 2u);
	ASSERT_EQ(g.edges.size(), 1u);
	expectMeetPoint(g, {1, 0}, 1, "dead_end", 0.01);
	expectMeetPoint(g, {15, 0}, 1, "dead_end", 0.01);
	EXPECT_NEAR(g.meetPoints[0].clearance, 1.0, 1e-6);
	EXPECT_NEAR(g.edges[0].length, 14.0, 0.01);
	EXPECT_NEAR(g.edges[0].min_clearance, 1.0, 1e-6);
	EXPECT_TRUE(g.warnings.empty());
}

// The same corridor from overlapping and crossing pieces: side walls
// sticking out past the end walls (X crossings), one side wall in two
// overlapping collinear pieces, an end wall touching a side wall in its
// middle (T contact) and a duplicated wall. Same GVG once split.
TEST(groundTruthGvg, wallsAreSplitAtCrossingsAndContacts)
{
	TWorld w;
	auto add = [&](TPoint2D a, TPoint2D b)
	{
		TWallSegment s;
		s.a = a;
		s.b = b;
		w.walls.push_back(s);
	};
	add({-1, -1}, {9, -1});
	add({7, -1}, {17, -1});  // overlaps the previous one over 7..9
	add({-1, 1}, {17, 1});
	add({0, -2}, {0, 2});    // crosses both side walls
	add({16, -1}, {16, 1});  // T contacts on both side walls
	add({16, 1}, {16, -1});  // duplicate, reversed
	w.updateBounds();
	w.free_point = TPoint2D(8, 0);
	const auto g = computeGroundTruthGvg(w);
	checkConsistent(g);
	ASSERT_EQ(g.meetPoints.size(), 2u);
	ASSERT_EQ(g.edges.size(), 1u);
	expectMeetPoint(g, {1, 0}, 1, "dead_end", 0.01);
	expectMeetPoint(g, {15, 0}, 1, "dead_end", 0.01);
	EXPECT_NEAR(g.edges[0].length, 14.0, 0.01);
	EXPECT_TRUE(g.warnings.empty());
}

// L: 9 m east-west arm (end wall x=-8), 9 m north arm (end wall y=8), outer
// corner (1,-1), inner corner (-1,1). Dead ends (-7,0) and (0,7); the corner
// vertex (1 - 1.1716, -1 + 1.1716) loses its spur into the outer corner and
// is no meet-point. One edge: 2 x (6 m straight + 0.8515 parabola).
TEST(groundTruthGvg, lTurnHasNoMeetPointAtTheCorner)
{
	const auto g = computeGroundTruthGvg(
	    worldOf({{{-8, -1}, {1, -1}, {1, 8}, {-1, 8}, {-1, 1}, {-8, 1}}}));
	checkConsistent(g);
	ASSERT_EQ(g.meetPoints.size(), 2u);
	ASSERT_EQ(g.edges.size(), 1u);
	expectMeetPoint(g, {-7, 0}, 1, "dead_end", 0.01);
	expectMeetPoint(g, {0, 7}, 1, "dead_end", 0.01);
	EXPECT_NEAR(g.edges[0].length, 2 * (6 + kArcL), 0.02);
	// The edge goes round the corner through the L vertex.
	double best = 1e9;
	for (const auto& p : g.edges[0].polyline)
		best =
		    std::min(best, (p - TPoint2D(1 - kLVertex, -1 + kLVertex)).norm());
	EXPECT_LT(best, 0.03);
	EXPECT_NEAR(g.edges[0].min_clearance, 1.0, 1e-3);
}

// T: cross corridor x in [-8,8], y in [-1,1]; stem x in [-1,1] down to -8.
// Junction (0,-0.25), degree 3, clearance 1.25; dead ends (-7,0), (7,0),
// (0,-7); edges: stem 6.75 m, each arm 6 + 1.0402 m.
TEST(groundTruthGvg, tJunction)
{
	const auto g = computeGroundTruthGvg(worldOf(
	    {{{-8, -1},
	      {-1, -1},
	      {-1, -8},
	      {1, -8},
	      {1, -1},
	      {8, -1},
	      {8, 1},
	      {-8, 1}}}));
	checkConsistent(g);
	ASSERT_EQ(g.meetPoints.size(), 4u);
	ASSERT_EQ(g.edges.size(), 3u);
	EXPECT_EQ(countDegree(g, 3), 1u);
	EXPECT_EQ(countDegree(g, 1), 3u);
	expectMeetPoint(g, {0, -0.25}, 3, "t_junction", 0.05);
	const auto* j = nearest(g, {0, -0.25});
	EXPECT_NEAR(j->position.x, 0, 1e-3);
	EXPECT_NEAR(j->position.y, -0.25, 1e-3);
	EXPECT_NEAR(j->clearance, 1.25, 1e-3);
	for (const TPoint2D p : {TPoint2D(-7, 0), {7, 0}, {0, -7}})
		expectMeetPoint(g, p, 1, "dead_end", 0.01);
	const auto* stem = edgeBetween(g, j->id, nearest(g, {0, -7})->id);
	ASSERT_NE(stem, nullptr);
	EXPECT_NEAR(stem->length, 6.75, 0.01);
	const auto* arm = edgeBetween(g, j->id, nearest(g, {7, 0})->id);
	ASSERT_NE(arm, nullptr);
	EXPECT_NEAR(arm->length, 6 + kArcT, 0.02);
}

// Crossing of two 16 m corridors: the four corners (+-1,+-1) are cocircular
// (several coincident Voronoi vertices): one degree-4 meet-point at (0,0),
// clearance sqrt(2); four dead ends at (+-7,0), (0,+-7); four 7 m edges.
TEST(groundTruthGvg, crossing)
{
	const auto g = computeGroundTruthGvg(worldOf(
	    {{{-8, -1},
	      {-1, -1},
	      {-1, -8},
	      {1, -8},
	      {1, -1},
	      {8, -1},
	      {8, 1},
	      {1, 1},
	      {1, 8},
	      {-1, 8},
	      {-1, 1},
	      {-8, 1}}}));
	checkConsistent(g);
	ASSERT_EQ(g.meetPoints.size(), 5u);
	ASSERT_EQ(g.edges.size(), 4u);
	EXPECT_EQ(countDegree(g, 4), 1u);
	EXPECT_EQ(countDegree(g, 1), 4u);
	expectMeetPoint(g, {0, 0}, 4, "crossing", 1e-3);
	EXPECT_NEAR(nearest(g, {0, 0})->clearance, std::sqrt(2.0), 1e-3);
	for (const auto& e : g.edges)
		EXPECT_NEAR(e.length, 7.0, 0.01);
}

// Corridor x in [-8,8] with a 2 x 0.2 m box in the middle: 0.9 m passages
// (clearance 0.45 >= 0.3). Junctions 1 m before each box face, equidistant
// to both walls and the face: (+-2, 0), degree 3; dead ends (+-7, 0); two
// parallel edges round the box (min clearance 0.45) + two 5 m edges.
TEST(groundTruthGvg, loopAroundABox)
{
	const auto g = computeGroundTruthGvg(
	    worldOf({rect(-8, -1, 8, 1), rect(-1, -0.1, 1, 0.1)}));
	checkConsistent(g);
	ASSERT_EQ(g.meetPoints.size(), 4u);
	ASSERT_EQ(g.edges.size(), 4u);
	expectMeetPoint(g, {-2, 0}, 3, "t_junction", 0.01);
	expectMeetPoint(g, {2, 0}, 3, "t_junction", 0.01);
	expectMeetPoint(g, {-7, 0}, 1, "dead_end", 0.01);
	expectMeetPoint(g, {7, 0}, 1, "dead_end", 0.01);
	const uint32_t a = nearest(g, {-2, 0})->id, b = nearest(g, {2, 0})->id;
	size_t around = 0;
	for (const auto& e : g.edges)
		if ((e.from == a && e.to == b) || (e.from == b && e.to == a))
		{
			around++;
			EXPECT_NEAR(e.min_clearance, 0.45, 0.01);
			EXPECT_GT(e.length, 4.0);
		}
	EXPECT_EQ(around, 2u);
	EXPECT_NEAR(edgeBetween(g, a, nearest(g, {-7, 0})->id)->length, 5, 0.01);
}

// Same corridor, box 2 x 1.4 m: 0.3 m gaps, narrower than the robot (0.6 m).
// From (-5,0) the far side is out of reach; the near side ends 1 m before
// the box face in a dead end (-2, 0) (its two branches into the gaps lose
// clearance 0.7 over 0.99 m: spurs). Dead ends (-7,0), (-2,0), one 5 m edge.
TEST(groundTruthGvg, blockingBoxLeavesADeadEnd)
{
	TWorld w = worldOf({rect(-8, -1, 8, 1), rect(-1, -0.7, 1, 0.7)});
	w.free_point = TPoint2D(-5, 0);
	const auto g = computeGroundTruthGvg(w);
	checkConsistent(g);
	ASSERT_EQ(g.meetPoints.size(), 2u);
	ASSERT_EQ(g.edges.size(), 1u);
	expectMeetPoint(g, {-7, 0}, 1, "dead_end", 0.01);
	expectMeetPoint(g, {-2, 0}, 1, "dead_end", 0.01);
	EXPECT_NEAR(g.edges[0].length, 5.0, 0.01);
	for (const auto& m : g.meetPoints)
		EXPECT_LT(m.position.x, -1.0);
	for (const auto& p : g.edges[0].polyline)
		EXPECT_LT(p.x, -1.0);

	// From the other side, the mirror image.
	w.free_point = TPoint2D(5, 0);
	const auto g2 = computeGroundTruthGvg(w);
	ASSERT_EQ(g2.meetPoints.size(), 2u);
	expectMeetPoint(g2, {2, 0}, 1, "dead_end", 0.01);
	expectMeetPoint(g2, {7, 0}, 1, "dead_end", 0.01);
}

// Square ring corridor (outer 10 x 10, inner block 6 x 6): the centre line
// has four L corners and no junction: one "loop" meet-point of degree 2 at a
// corner vertex (largest clearance, 1.1716) and one self edge of length
// 4 x (6 + 2 x 0.8515).
TEST(groundTruthGvg, ringCorridorIsALoop)
{
	const auto g =
	    computeGroundTruthGvg(worldOf({rect(0, 0, 10, 10), rect(2, 2, 8, 8)}));
	checkConsistent(g);
	ASSERT_EQ(g.meetPoints.size(), 1u);
	ASSERT_EQ(g.edges.size(), 1u);
	EXPECT_EQ(g.meetPoints[0].type, "loop");
	EXPECT_EQ(g.meetPoints[0].degree, 2u);
	EXPECT_NEAR(g.meetPoints[0].clearance, kLVertex, 1e-3);
	EXPECT_EQ(g.edges[0].from, 0u);
	EXPECT_EQ(g.edges[0].to, 0u);
	EXPECT_NEAR(g.edges[0].length, 4 * (6 + 2 * kArcL), 0.05);
}

// 3 x 3 grid of corridor centre lines (x, y in {1, 7, 13}) left between
// four 4 x 4 blocks in a 14 x 14 square. Of the 9 grid intersections the
// four outer corners are L turns (degree 2: no meet-point), the four side
// middles are T junctions at 0.25 m into the stem, e.g. (7, 1.25), and the
// centre is a crossing (7,7): 5 meet-points. Edges: 4 spokes T-centre of
// 0.75 + 4 + 1 = 5.75 m and 4 ring edges T-corner-T of
// 2 x (1.0402 + 4 + 0.8515) m: 8 edges.
TEST(groundTruthGvg, gridOfBlocks)
{
	const auto g = computeGroundTruthGvg(worldOf(
	    {rect(0, 0, 14, 14), rect(2, 2, 6, 6), rect(8, 2, 12, 6),
	     rect(2, 8, 6, 12), rect(8, 8, 12, 12)}));
	checkConsistent(g);
	ASSERT_EQ(g.meetPoints.size(), 5u);
	ASSERT_EQ(g.edges.size(), 8u);
	expectMeetPoint(g, {7, 7}, 4, "crossing", 1e-3);
	for (const TPoint2D p :
	     {TPoint2D(7, 1.25), {7, 12.75}, {1.25, 7}, {12.75, 7}})
		expectMeetPoint(g, p, 3, "t_junction", 1e-3);
	const uint32_t c = nearest(g, {7, 7})->id;
	size_t spokes = 0, ring = 0;
	for (const auto& e : g.edges)
		if (e.from == c || e.to == c)
		{
			spokes++;
			EXPECT_NEAR(e.length, 5.75, 0.01);
		}
		else
		{
			ring++;
			EXPECT_NEAR(e.length, 2 * (kArcT + 4 + kArcL), 0.03);
		}
	EXPECT_EQ(spokes, 4u);
	EXPECT_EQ(ring, 4u);
}

// 3 horizontal and 3 vertical corridors (centre lines 0, 6, 12) running 4 m
// past the outer ones and closed there: 9 crossings of degree 4, 12 dead
// ends 1 m from the end walls (e.g. (-3, 0)); 12 edges of 6 m between
// crossings, 12 stubs of 3 m.
TEST(groundTruthGvg, gridOfCrossings)
{
	const std::vector<double> c = {0, 6, 12};
	TWorld w;
	auto add = [&](TPoint2D a, TPoint2D b)
	{
		TWallSegment s;
		s.a = a;
		s.b = b;
		w.walls.push_back(s);
	};
	// Breaks of a side wall where the crossing corridors pass.
	const std::vector<double> cuts = {-4, -1, 1, 5, 7, 11, 13, 16};
	for (double k : c)
	{
		for (size_t i = 0; i + 1 < cuts.size(); i += 2)
			for (double side : {-1.0, 1.0})
			{
				add({cuts[i], k + side}, {cuts[i + 1], k + side});
				add({k + side, cuts[i]}, {k + side, cuts[i + 1]});
			}
		add({-4, k - 1}, {-4, k + 1});
		add({16, k - 1}, {16, k + 1});
		add({k - 1, -4}, {k + 1, -4});
		add({k - 1, 16}, {k + 1, 16});
	}
	w.updateBounds();
	const auto g = computeGroundTruthGvg(w);
	checkConsistent(g);
	EXPECT_EQ(g.meetPoints.size(), 21u);
	EXPECT_EQ(countDegree(g, 4), 9u);
	EXPECT_EQ(countDegree(g, 1), 12u);
	ASSERT_EQ(g.edges.size(), 24u);
	for (double x : c)
		for (double y : c)
			expectMeetPoint(g, {x, y}, 4, "crossing", 1e-3);
	for (double k : c)
		for (const TPoint2D p : {TPoint2D(-3, k), {15, k}, {k, -3}, {k, 15}})
			expectMeetPoint(g, p, 1, "dead_end", 0.01);
	size_t six = 0, three = 0;
	for (const auto& e : g.edges)
	{
		six += std::abs(e.length - 6) < 0.01 ? 1 : 0;
		three += std::abs(e.length - 3) < 0.01 ? 1 : 0;
	}
	EXPECT_EQ(six, 12u);
	EXPECT_EQ(three, 12u);
}

// A wide room (8 x 5 m) at the end of a corridor: clearance 2.5 >= 2 makes
// its end "open_space" rather than a dead end.
TEST(groundTruthGvg, openSpaceByClearance)
{
	const auto g = computeGroundTruthGvg(worldOf({rect(0, 0, 8, 5)}));
	checkConsistent(g);
	ASSERT_EQ(g.meetPoints.size(), 2u);
	for (const auto& m : g.meetPoints)
	{
		EXPECT_EQ(m.degree, 1u);
		EXPECT_EQ(m.type, "open_space");
		EXPECT_NEAR(m.clearance, 2.5, 1e-3);
	}
	ASSERT_EQ(g.edges.size(), 1u);
	EXPECT_NEAR(g.edges[0].length, 3.0, 0.01);  // from x=2.5 to 5.5
}

TEST(groundTruthGvg, optionsRoundTrip)
{
	TTrueGvgOptions o;
	o.robot_radius = 0.25;
	o.merge_distance = 0.2;
	mrpt::config::CConfigFileMemory cfg;
	o.saveToConfigFile(cfg, "gt");
	// Read back from the text, as a user's .ini would be.
	const mrpt::config::CConfigFileMemory parsed(cfg.getContent());
	EXPECT_NE(cfg.getContent().find("robot_radius"), std::string::npos);
	TTrueGvgOptions r;
	r.loadFromConfigFile(parsed, "gt");
	EXPECT_DOUBLE_EQ(r.robot_radius, 0.25);
	EXPECT_DOUBLE_EQ(r.merge_distance, 0.2);
	EXPECT_DOUBLE_EQ(r.sample_step, o.sample_step);
}

namespace
{
std::string writeTemp(const std::string& name, const std::string& text)
{
	const auto p = std::filesystem::temp_directory_path() /
	               ("gvgmap_gt_" + std::to_string(::getpid()) + "_" + name);
	std::ofstream(p) << text;
	return p.string();
}
std::string readError(const std::string& file)
{
	try
	{
		readGroundTruthGvg(file);
	}
	catch (const std::runtime_error& e)
	{
		return e.what();
	}
	return "";
}
}  // namespace

TEST(groundTruthGvg, jsonRoundTrip)
{
	const auto g = computeGroundTruthGvg(worldOf(
	    {{{-8, -1},
	      {-1, -1},
	      {-1, -8},
	      {1, -8},
	      {1, -1},
	      {8, -1},
	      {8, 1},
	      {-8, 1}}}));
	const std::string f = writeTemp(
	    "ok.json", "{\"world\": \"t\", \"gvg\": " + trueGvgToJson(g) + "}");
	const auto r = readGroundTruthGvg(f);
	ASSERT_EQ(r.meetPoints.size(), g.meetPoints.size());
	ASSERT_EQ(r.edges.size(), g.edges.size());
	for (size_t i = 0; i < g.meetPoints.size(); i++)
	{
		EXPECT_EQ(r.meetPoints[i].id, g.meetPoints[i].id);
		EXPECT_EQ(r.meetPoints[i].type, g.meetPoints[i].type);
		EXPECT_EQ(r.meetPoints[i].degree, g.meetPoints[i].degree);
		EXPECT_DOUBLE_EQ(
		    r.meetPoints[i].position.x, g.meetPoints[i].position.x);
		EXPECT_DOUBLE_EQ(r.meetPoints[i].clearance, g.meetPoints[i].clearance);
	}
	for (size_t i = 0; i < g.edges.size(); i++)
	{
		EXPECT_EQ(r.edges[i].from, g.edges[i].from);
		EXPECT_EQ(r.edges[i].to, g.edges[i].to);
		EXPECT_DOUBLE_EQ(r.edges[i].length, g.edges[i].length);
		ASSERT_EQ(r.edges[i].polyline.size(), g.edges[i].polyline.size());
		EXPECT_NEAR(r.edges[i].polyline[1].y, g.edges[i].polyline[1].y, 1e-4);
	}
	EXPECT_DOUBLE_EQ(r.robotRadius, 0.3);
	std::filesystem::remove(f);
}

TEST(groundTruthGvg, sceneWallsAndPath)
{
	const std::string f = writeTemp(
	    "scene.json",
	    "{\"world\": {\"name\": \"w\", \"walls\": [[0, 0, 1, 0], "
	    "[2, 2, 2, 2.12]]}, \"poses\": [{\"t\": 0, \"x\": 1.5, \"y\": "
	    "-2, \"yaw\": 0.25}], \"gvg\": " +
	        trueGvgToJson(TTrueGvg()) + "}");
	TTruthScene s;
	readGroundTruthGvg(f, &s);
	ASSERT_EQ(s.walls.size(), 2u);
	EXPECT_DOUBLE_EQ(s.walls[1].second.y, 2.12);
	ASSERT_EQ(s.path.size(), 1u);
	EXPECT_DOUBLE_EQ(s.path[0].x, 1.5);
	EXPECT_DOUBLE_EQ(s.path[0].phi, 0.25);
	// 1 m at 0.05 m: 21 points, ends included; 0.12 m: 4 points (0.04 m).
	const auto pts = sampleWalls(s, 0.05);
	ASSERT_EQ(pts.size(), 21u + 4u);
	EXPECT_DOUBLE_EQ(pts[20].x, 1.0);
	EXPECT_NEAR(pts[22].y, 2.04, 1e-12);
	EXPECT_DOUBLE_EQ(pts[24].y, 2.12);
	EXPECT_THROW(sampleWalls(s, 0), std::invalid_argument);
	std::filesystem::remove(f);

	// Files without walls or poses (before 2026-12-22): an empty scene; a
	// bad wall names the file and the key.
	const std::string gvg = "\"gvg\": " + trueGvgToJson(TTrueGvg());
	const std::string old =
	    writeTemp("old.json", "{\"world\": {}, " + gvg + "}");
	TTruthScene none;
	readGroundTruthGvg(old, &none);
	EXPECT_TRUE(none.walls.empty());
	EXPECT_TRUE(none.path.empty());
	std::filesystem::remove(old);
	const std::string bad = writeTemp(
	    "badwall.json", "{\"world\": {\"walls\": [[0, 0, 1]]}, " + gvg + "}");
	try
	{
		readGroundTruthGvg(bad, &none);
		ADD_FAILURE() << "no error";
	}
	catch (const std::runtime_error& e)
	{
		EXPECT_NE(
		    std::string(e.what()).find(bad + ": world.walls[0]"),
		    std::string::npos)
		    << e.what();
	}
	std::filesystem::remove(bad);
}

TEST(groundTruthGvg, jsonErrorsNameFileAndKey)
{
	const std::string noGvg = writeTemp("nogvg.json", "{\"world\": 1}");
	EXPECT_NE(
	    readError(noGvg).find(noGvg + ": gvg: missing"), std::string::npos)
	    << readError(noGvg);
	const std::string badX = writeTemp(
	    "badx.json",
	    "{\"gvg\": {\"meet_points\": [{\"id\": 0, \"x\": \"a\", \"y\": 0, "
	    "\"type\": \"dead_end\", \"degree\": 1, \"clearance\": 1}], "
	    "\"edges\": []}}");
	EXPECT_NE(
	    readError(badX).find(badX + ": gvg.meet_points[0].x: not a number"),
	    std::string::npos)
	    << readError(badX);
	const std::string badEdge = writeTemp(
	    "badedge.json",
	    "{\"gvg\": {\"meet_points\": [], \"edges\": [{\"id\": 0, \"from\": 0, "
	    "\"to\": 3, \"length\": 1, \"min_clearance\": 1, \"polyline\": []}]}}");
	EXPECT_NE(
	    readError(badEdge).find("gvg.edges[0].from: no meet-point with id 0"),
	    std::string::npos)
	    << readError(badEdge);
	const std::string noEdges =
	    writeTemp("noedges.json", "{\"gvg\": {\"meet_points\": []}}");
	EXPECT_NE(readError(noEdges).find("gvg.edges: missing"), std::string::npos);
	const std::string notJson = writeTemp("bad.json", "{\"gvg\": ");
	EXPECT_NE(
	    readError(notJson).find(notJson + ": not valid JSON"),
	    std::string::npos);
	EXPECT_NE(
	    readError("/nonexistent/gt.json")
	        .find("/nonexistent/gt.json: cannot open"),
	    std::string::npos);
	for (const auto& f : {noGvg, badX, badEdge, noEdges, notJson})
		std::filesystem::remove(f);
}
