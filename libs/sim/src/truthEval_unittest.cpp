/* Scoring hand-built maps against a hand-built truth: a T junction at the
 * origin with dead ends at (-7,0), (7,0) and (0,-7). */
#include <gtest/gtest.h>
#include <gvgmap/sim/truthEval.h>

#include <cmath>

using namespace gvgmap;
using namespace gvgmap::sim;
using laser::TMeetPointType;
using mrpt::math::TPoint2D;

namespace
{
TTrueGvg truthT()
{
	TTrueGvg t;
	auto mp = [&](double x, double y, uint32_t deg, const char* type)
	{
		TTrueMeetPoint m;
		m.id = static_cast<uint32_t>(t.meetPoints.size());
		m.position = {x, y};
		m.degree = deg;
		m.clearance = 1;
		m.type = type;
		t.meetPoints.push_back(m);
	};
	mp(0, 0, 3, "t_junction");  // 0
	mp(-7, 0, 1, "dead_end");   // 1
	mp(7, 0, 1, "dead_end");    // 2
	mp(0, -7, 1, "dead_end");   // 3
	for (uint32_t to : {1u, 2u, 3u})
	{
		TTrueEdge e;
		e.id = static_cast<uint32_t>(t.edges.size());
		e.from = 0;
		e.to = to;
		t.edges.push_back(e);
	}
	return t;
}

uint32_t addNode(
    gvg::TGvgGraph& g, double x, double y, TMeetPointType type, uint32_t degree)
{
	gvg::TMeetPoint n;
	n.id = static_cast<uint32_t>(g.nodes.size());
	n.type = type;
	n.degree = degree;
	n.mapPose = {x, y, 0};
	n.pose = {x + 50, y, 0};  // odometry frame differs: mapPose is used
	g.nodes.push_back(n);
	return n.id;
}
void addEdge(gvg::TGvgGraph& g, uint32_t a, uint32_t b, bool revisit = false)
{
	gvg::TGvgEdge e;
	e.id = static_cast<uint32_t>(g.edges.size());
	e.from = a;
	e.to = b;
	e.revisit = revisit;
	g.edges.push_back(e);
}

// The map of truthT() with position errors 0.1, 0.2, 0.3, 0.4 m; node ids
// are not the true ids (the junction is map node 3).
gvg::TGvgGraph perfectMap()
{
	gvg::TGvgGraph g;
	addNode(g, -7, 0.2, TMeetPointType::DeadEnd, 1);           // 0 -> true 1
	addNode(g, 7.3, 0, TMeetPointType::DeadEnd, 1);            // 1 -> true 2
	addNode(g, 0, -7.4, TMeetPointType::ObstacleBlocking, 1);  // 2 -> true 3
	addNode(g, 0.1, 0, TMeetPointType::TJunctionEnd, 3);       // 3 -> true 0
	addEdge(g, 3, 0);
	addEdge(g, 1, 3);
	addEdge(g, 3, 2);
	return g;
}
}  // namespace

TEST(truthEval, perfectMap)
{
	const auto ev = evaluateAgainstTruth(perfectMap(), truthT());
	EXPECT_EQ(ev.meetPoints.map_count, 4u);
	EXPECT_EQ(ev.meetPoints.truth_count, 4u);
	EXPECT_EQ(ev.meetPoints.matched, 4u);
	EXPECT_DOUBLE_EQ(ev.meetPoints.precision, 1.0);
	EXPECT_DOUBLE_EQ(ev.meetPoints.recall, 1.0);
	EXPECT_NEAR(ev.meetPoints.median_error, 0.25, 1e-9);
	EXPECT_NEAR(ev.meetPoints.max_error, 0.4, 1e-9);
	EXPECT_EQ(ev.junctions.map_count, 1u);
	EXPECT_EQ(ev.junctions.truth_count, 1u);
	EXPECT_DOUBLE_EQ(ev.junctions.precision, 1.0);
	EXPECT_DOUBLE_EQ(ev.junctions.recall, 1.0);
	EXPECT_NEAR(ev.junctions.median_error, 0.1, 1e-9);
	EXPECT_EQ(ev.type_compared, 4u);
	EXPECT_DOUBLE_EQ(ev.type_accuracy, 1.0);
	EXPECT_EQ(ev.matched_edges, 3u);
	EXPECT_DOUBLE_EQ(ev.edge_precision, 1.0);
	EXPECT_DOUBLE_EQ(ev.edge_recall, 1.0);
	EXPECT_TRUE(ev.topology_equal);
	// Matches by increasing distance: (3,0) 0.1 first.
	ASSERT_EQ(ev.meetPoints.matches.size(), 4u);
	EXPECT_EQ(ev.meetPoints.matches[0], std::make_pair(3u, 0u));

	const std::string j = truthEvalToJson(ev, TTruthEvalOptions());
	EXPECT_NE(j.find("\"topology_equal\": true"), std::string::npos);
	EXPECT_NE(j.find("\"radius_m\": 0.5"), std::string::npos);
	EXPECT_NE(j.find("\"type_accuracy\": 1"), std::string::npos);
}

// No map node for the dead end (0,-7), nor its edge.
TEST(truthEval, missingNode)
{
	auto g = perfectMap();
	g.nodes.pop_back();  // can't drop node 2 without renumbering: rebuild
	g = gvg::TGvgGraph();
	addNode(g, -7, 0.2, TMeetPointType::DeadEnd, 1);
	addNode(g, 7.3, 0, TMeetPointType::DeadEnd, 1);
	addNode(g, 0.1, 0, TMeetPointType::TJunctionLeft, 3);
	addEdge(g, 2, 0);
	addEdge(g, 1, 2);
	const auto ev = evaluateAgainstTruth(g, truthT());
	EXPECT_EQ(ev.meetPoints.matched, 3u);
	EXPECT_DOUBLE_EQ(ev.meetPoints.precision, 1.0);
	EXPECT_DOUBLE_EQ(ev.meetPoints.recall, 0.75);
	EXPECT_NEAR(ev.meetPoints.f1, 2 * 0.75 / 1.75, 1e-12);
	EXPECT_EQ(ev.meetPoints.unmatched_truth, std::vector<uint32_t>{3});
	EXPECT_TRUE(ev.meetPoints.unmatched_map.empty());
	EXPECT_DOUBLE_EQ(ev.junctions.recall, 1.0);
	EXPECT_EQ(ev.matched_edges, 2u);
	EXPECT_DOUBLE_EQ(ev.edge_precision, 1.0);
	EXPECT_DOUBLE_EQ(ev.edge_recall, 2.0 / 3.0);
	EXPECT_EQ(ev.unmatched_true_edges, std::vector<uint32_t>{2});
	EXPECT_FALSE(ev.topology_equal);
}

// An extra dead end at (3,3) hanging off the junction.
TEST(truthEval, spuriousNode)
{
	auto g = perfectMap();
	const uint32_t x = addNode(g, 3, 3, TMeetPointType::DeadEnd, 1);
	addEdge(g, 3, x);
	g.nodes[3].degree = 4;
	g.nodes[3].type = TMeetPointType::Crossing;
	const auto ev = evaluateAgainstTruth(g, truthT());
	EXPECT_EQ(ev.meetPoints.map_count, 5u);
	EXPECT_EQ(ev.meetPoints.matched, 4u);
	EXPECT_DOUBLE_EQ(ev.meetPoints.precision, 0.8);
	EXPECT_DOUBLE_EQ(ev.meetPoints.recall, 1.0);
	EXPECT_EQ(ev.meetPoints.unmatched_map, std::vector<uint32_t>{4});
	// The junction is now typed crossing: 3 of 4 types right.
	EXPECT_EQ(ev.type_correct, 3u);
	EXPECT_DOUBLE_EQ(ev.type_accuracy, 0.75);
	EXPECT_EQ(ev.matched_edges, 3u);
	EXPECT_DOUBLE_EQ(ev.edge_precision, 0.75);
	EXPECT_DOUBLE_EQ(ev.edge_recall, 1.0);
	EXPECT_EQ(ev.unmatched_map_edges, std::vector<uint32_t>{3});
	EXPECT_FALSE(ev.topology_equal);
}

// Edge 2 joins the two dead ends (0,-7) and (-7,0) instead of the junction.
TEST(truthEval, wrongEdge)
{
	auto g = perfectMap();
	g.edges[2].from = 2;
	g.edges[2].to = 0;
	const auto ev = evaluateAgainstTruth(g, truthT());
	EXPECT_TRUE(ev.meetPoints.unmatched_map.empty());
	EXPECT_TRUE(ev.meetPoints.unmatched_truth.empty());
	EXPECT_EQ(ev.matched_edges, 2u);
	EXPECT_DOUBLE_EQ(ev.edge_precision, 2.0 / 3.0);
	EXPECT_DOUBLE_EQ(ev.edge_recall, 2.0 / 3.0);
	EXPECT_EQ(ev.unmatched_map_edges, std::vector<uint32_t>{2});
	EXPECT_EQ(ev.unmatched_true_edges, std::vector<uint32_t>{2});
	EXPECT_FALSE(ev.topology_equal);
}

// A revisit edge re-traversing 0-1 is one edge too many.
TEST(truthEval, revisitEdgesCountWithMultiplicity)
{
	auto g = perfectMap();
	addEdge(g, 0, 3, true);
	const auto ev = evaluateAgainstTruth(g, truthT());
	EXPECT_EQ(ev.map_edges, 4u);
	EXPECT_EQ(ev.matched_edges, 3u);
	EXPECT_DOUBLE_EQ(ev.edge_precision, 0.75);
	EXPECT_DOUBLE_EQ(ev.edge_recall, 1.0);
	EXPECT_FALSE(ev.topology_equal);

	// Two true edges between the same pair (a loop round an obstacle):
	// the second map edge matches the second true edge.
	auto t = truthT();
	TTrueEdge e;
	e.id = 3;
	e.from = 0;
	e.to = 1;
	t.edges.push_back(e);
	const auto ev2 = evaluateAgainstTruth(g, t);
	EXPECT_EQ(ev2.matched_edges, 4u);
	EXPECT_TRUE(ev2.topology_equal);
}

// Beyond the radius nothing matches; a wider radius matches.
TEST(truthEval, radius)
{
	auto g = perfectMap();
	g.nodes[1].mapPose.x = 7.6;  // 0.6 m off
	const auto ev = evaluateAgainstTruth(g, truthT());
	EXPECT_EQ(ev.meetPoints.matched, 3u);
	EXPECT_EQ(ev.meetPoints.unmatched_map, std::vector<uint32_t>{1});
	EXPECT_EQ(ev.meetPoints.unmatched_truth, std::vector<uint32_t>{2});
	EXPECT_EQ(ev.matched_edges, 2u);  // the edge to node 1 no longer counts
	TTruthEvalOptions o;
	o.radius = 1.0;
	EXPECT_TRUE(evaluateAgainstTruth(g, truthT(), o).topology_equal);
}

TEST(truthEval, emptyMap)
{
	const auto ev = evaluateAgainstTruth(gvg::TGvgGraph(), truthT());
	EXPECT_DOUBLE_EQ(ev.meetPoints.precision, 1.0);
	EXPECT_DOUBLE_EQ(ev.meetPoints.recall, 0.0);
	EXPECT_TRUE(std::isnan(ev.type_accuracy));
	EXPECT_DOUBLE_EQ(ev.edge_recall, 0.0);
	EXPECT_FALSE(ev.topology_equal);
	const std::string j = truthEvalToJson(ev, TTruthEvalOptions());
	EXPECT_NE(j.find("\"type_accuracy\": null"), std::string::npos);
}

TEST(truthEval, coarseTypes)
{
	gvg::TMeetPoint n;
	n.type = TMeetPointType::TJunctionRight;
	EXPECT_EQ(coarseMapType(n), "t_junction");
	n.type = TMeetPointType::ObstacleBlocking;
	EXPECT_EQ(coarseMapType(n), "dead_end");
	n.type = TMeetPointType::Unknown;
	n.degree = 4;
	EXPECT_EQ(coarseMapType(n), "crossing");
	n.degree = 6;
	EXPECT_EQ(coarseMapType(n), "open_space");
	n.type = TMeetPointType::ObstacleAvoidable;
	n.degree = 3;
	EXPECT_EQ(coarseMapType(n), "t_junction");
}

// The ground truth of a world scored against itself (its meet-points as
// map nodes) is a perfect topology.
TEST(truthEval, truthAgainstItself)
{
	TWorld w;
	const std::vector<TPoint2D> pl = {{-8, -1}, {-1, -1}, {-1, -8}, {1, -8},
	                                  {1, -1},  {8, -1},  {8, 1},   {-8, 1}};
	for (size_t i = 0; i < pl.size(); i++)
	{
		TWallSegment s;
		s.a = pl[i];
		s.b = pl[(i + 1) % pl.size()];
		w.walls.push_back(s);
	}
	const auto t = computeGroundTruthGvg(w);
	gvg::TGvgGraph g;
	for (const auto& m : t.meetPoints)
		addNode(
		    g, m.position.x, m.position.y,
		    m.degree == 3 ? TMeetPointType::TJunctionEnd
		                  : TMeetPointType::DeadEnd,
		    m.degree);
	for (const auto& e : t.edges)
		addEdge(g, e.to, e.from);
	const auto ev = evaluateAgainstTruth(g, t);
	EXPECT_TRUE(ev.topology_equal);
	EXPECT_DOUBLE_EQ(ev.type_accuracy, 1.0);
	EXPECT_NEAR(ev.meetPoints.max_error, 0, 1e-12);
}

// Corridor junctions: the true junctions not typed open_space. A hall's
// junction (open_space, degree 3) the map leaves out lowers the junction
// recall but not the corridor-junction recall; a map junction on it still
// counts as correct (precision).
TEST(truthEval, corridorJunctionsLeaveOutOpenSpaces)
{
	TTrueGvg t = truthT();
	TTrueMeetPoint hall;
	hall.id = static_cast<uint32_t>(t.meetPoints.size());  // 4
	hall.position = {0, 10};
	hall.degree = 3;
	hall.clearance = 2.5;
	hall.type = "open_space";
	t.meetPoints.push_back(hall);

	gvg::TGvgGraph g = perfectMap();
	{
		const auto e = evaluateAgainstTruth(g, t);
		EXPECT_EQ(e.junctions.truth_count, 2u);
		EXPECT_EQ(e.junctions.matched, 1u);
		EXPECT_DOUBLE_EQ(e.junctions.recall, 0.5);
		EXPECT_EQ(e.corridorJunctions.truth_count, 1u);
		EXPECT_EQ(e.corridorJunctions.matched, 1u);
		EXPECT_DOUBLE_EQ(e.corridorJunctions.recall, 1.0);
		EXPECT_DOUBLE_EQ(e.corridorJunctions.precision, 1.0);
		EXPECT_NEAR(e.corridorJunctions.median_error, 0.1, 1e-12);
		EXPECT_TRUE(e.corridorJunctions.unmatched_truth.empty());
	}
	// The map's junction moved off the T (0.6 m): the corridor junction is
	// missed, and a junction on the hall's counts for precision only.
	g.nodes[3].mapPose.x = 0.6;
	addNode(g, 0.2, 10, TMeetPointType::OpenSpace, 3);
	const auto e = evaluateAgainstTruth(g, t);
	EXPECT_EQ(e.corridorJunctions.matched, 0u);
	EXPECT_DOUBLE_EQ(e.corridorJunctions.recall, 0.0);
	EXPECT_DOUBLE_EQ(e.corridorJunctions.precision, 0.5);
	EXPECT_EQ(e.corridorJunctions.unmatched_truth, std::vector<uint32_t>{0});
	EXPECT_EQ(e.corridorJunctions.unmatched_map, std::vector<uint32_t>{3});
	EXPECT_DOUBLE_EQ(e.junctions.recall, 0.5);
	EXPECT_NE(
	    truthEvalToJson(e, TTruthEvalOptions()).find("\"corridor_junctions\""),
	    std::string::npos);
}
