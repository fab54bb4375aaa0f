#include <gtest/gtest.h>
#include <gvgmap/gvg/seenJunctions.h>
#include <mrpt/core/bits_math.h>
#include <mrpt/math/wrap2pi.h>
#include <mrpt/poses/CPose2D.h>

#include <cmath>

using namespace gvgmap::gvg;
using mrpt::DEG2RAD;
using mrpt::math::TPoint2D;
using mrpt::math::TPose2D;

namespace
{
TJunctionSighting sighting(double x, double y, std::vector<double> deg = {})
{
	TJunctionSighting s;
	s.at = {x, y};
	for (double d : deg)
		s.branches.push_back(DEG2RAD(d));
	return s;
}
}  // namespace

TEST(seenJunctions, groupsGatherNearbySightingsLargestFirst)
{
	std::vector<TJunctionSighting> s;
	// 3 views around (0, 0), 5 around (1, 0), 1 at (5, 5).
	for (double dx : {-0.05, 0.0, 0.05})
		s.push_back(sighting(dx, 0.02));
	for (int i = 0; i < 5; i++)
		s.push_back(sighting(1.0 + 0.02 * i, -0.02));
	s.push_back(sighting(5, 5));
	const auto g = groupSightings(s, 0.3);
	ASSERT_EQ(g.size(), 3u);
	EXPECT_EQ(g[0].views.size(), 5u);
	EXPECT_NEAR(g[0].mean.x, 1.04, 1e-9);
	EXPECT_NEAR(g[0].mean.y, -0.02, 1e-9);
	EXPECT_EQ(g[1].views, (std::vector<size_t>{0, 1, 2}));
	EXPECT_NEAR(g[1].mean.x, 0.0, 1e-9);
	EXPECT_EQ(g[2].views, (std::vector<size_t>{8}));
	// 0.3 m apart and more: not one place.
	EXPECT_EQ(
	    groupSightings({sighting(0, 0), sighting(0.31, 0)}, 0.3).size(), 2u);
	EXPECT_TRUE(groupSightings({}, 0.3).empty());
}

TEST(seenJunctions, branchesAreThoseMostViewsAgreeOn)
{
	// A T: branches at 0, 90 and 180 deg in every view (a few degrees of
	// noise, one view across the +-180 wrap), a stray branch in one view,
	// and a view merged from three vertices (no branches).
	std::vector<TJunctionSighting> s = {
	    sighting(0, 0, {2, 88, 178}), sighting(0, 0, {-2, 92, -179}),
	    sighting(0, 0, {0, 90, 180, -60}), sighting(0, 0, {1, 91, 179}),
	    sighting(0, 0)};
	const std::vector<size_t> all = {0, 1, 2, 3, 4};
	const auto b = voteBranches(s, all, 3, 0.4, DEG2RAD(30));
	ASSERT_TRUE(b.has_value());
	ASSERT_EQ(b->size(), 3u);
	EXPECT_NEAR((*b)[0], DEG2RAD(0.25), 1e-9);
	EXPECT_NEAR((*b)[1], DEG2RAD(90.25), 1e-9);
	EXPECT_NEAR(
	    std::abs(mrpt::math::wrapToPi((*b)[2] - M_PI)), DEG2RAD(0.5), 1e-9);
	// Too few views with branches.
	EXPECT_FALSE(voteBranches(s, all, 5, 0.4, DEG2RAD(30)).has_value());
	// A bend (two branches) is no junction; five branches are no one
	// junction.
	EXPECT_FALSE(voteBranches(
	                 {sighting(0, 0, {0, 90}), sighting(0, 0, {0, 90})}, {0, 1},
	                 1, 0.4, DEG2RAD(30))
	                 .has_value());
	EXPECT_FALSE(
	    voteBranches(
	        {sighting(0, 0, {0, 72, 144, -144, -72})}, {0}, 1, 0.4, DEG2RAD(30))
	        .has_value());
}

TEST(seenJunctions, insertJunctionSplitsTheEdgeThroughTheExit)
{
	// Node 0 at (0, 0) facing +y, its exit east leading to node 1 at (4, 0)
	// (edge 0, 0 -> 1); a junction found at (1, 0) on that edge.
	TGvgGraph g;
	g.nodes.resize(2);
	g.nodes[0].id = 0;
	g.nodes[0].pose = TPose2D(0, 0, M_PI / 2);
	g.nodes[0].exits = {{0.0, true, 0}, {M_PI / 2, true, -1}, {M_PI, true, -1}};
	g.nodes[1].id = 1;
	g.nodes[1].pose = TPose2D(4, 0, 0);
	g.nodes[1].exits = {{M_PI, true, 0}};
	TGvgEdge e;
	e.id = 0;
	e.from = 0;
	e.to = 1;
	e.length = 4.1;
	e.polyline = {{0, 0}, {0, -2}, {0, -4}};  // in node 0's frame
	e.relPose.mean = mrpt::poses::CPose2D(TPose2D(0, -4, -M_PI / 2));
	g.edges.push_back(e);

	TMeetPoint p;
	p.pose = TPose2D(1, 0, 0);
	p.exits = {{M_PI, true, -1}, {0, true, -1}, {-M_PI / 2, true, -1}};
	const uint32_t id = insertJunction(g, 0, 0, p, 0, 1);
	ASSERT_EQ(id, 2u);
	ASSERT_EQ(g.nodes.size(), 3u);
	ASSERT_EQ(g.edges.size(), 2u);
	// The old edge now runs from the new junction to node 1.
	const auto& moved = g.edges[0];
	EXPECT_EQ(moved.from, 2u);
	EXPECT_EQ(moved.to, 1u);
	EXPECT_NEAR(moved.length, 3.1, 1e-9);
	EXPECT_NEAR(moved.relPose.mean.x(), 3, 1e-9);  // node 1 in p's frame
	EXPECT_NEAR(moved.relPose.mean.y(), 0, 1e-9);
	EXPECT_NEAR(moved.relPose.mean.phi(), 0, 1e-9);
	EXPECT_NEAR(moved.polyline.back().x, 3, 1e-9);
	EXPECT_NEAR(moved.polyline.back().y, 0, 1e-9);
	EXPECT_NEAR(moved.polyline.front().x, -1, 1e-9);
	// The link from node 0's exit to the junction's way back.
	const auto& link = g.edges[1];
	EXPECT_EQ(link.from, 0u);
	EXPECT_EQ(link.to, 2u);
	EXPECT_NEAR(link.length, 1, 1e-9);
	EXPECT_NEAR(link.relPose.mean.x(), 0, 1e-9);  // in node 0's frame
	EXPECT_NEAR(link.relPose.mean.y(), -1, 1e-9);
	EXPECT_EQ(g.nodes[0].exits[0].edge, 1);
	EXPECT_EQ(g.nodes[2].exits[0].edge, 1);
	EXPECT_EQ(g.nodes[2].exits[1].edge, 0);
	EXPECT_EQ(g.nodes[2].exits[2].edge, -1);
	EXPECT_EQ(g.nodes[1].exits[0].edge, 0);  // node 1 still ends edge 0
	// The edge stored the other way round (1 -> 0): it now ends at p.
	TGvgGraph h = g;
	h.nodes.pop_back();
	h.edges = {e};
	std::swap(h.edges[0].from, h.edges[0].to);
	h.edges[0].relPose.mean = mrpt::poses::CPose2D(TPose2D(-4, 0, M_PI / 2));
	h.nodes[0].exits[0].edge = 0;
	insertJunction(h, 0, 0, p, 0, 1);
	EXPECT_EQ(h.edges[0].from, 1u);
	EXPECT_EQ(h.edges[0].to, 2u);
	EXPECT_NEAR(h.edges[0].relPose.mean.x(), -3, 1e-9);  // p in node 1's frame
	EXPECT_NEAR(h.edges[0].relPose.mean.y(), 0, 1e-9);
	EXPECT_NEAR(h.edges[0].relPose.mean.phi(), 0, 1e-9);
}

namespace
{
// Node 0 at the origin (exits east along edge 0 to node 1 at (4, 0),
// north, west) and node 1; views of node 0 itself and of a junction at
// (1, 0) with a branch south.
struct TScene
{
	TGvgGraph g;
	std::vector<TJunctionSighting> s;
	TScene(int newViews)
	{
		g.nodes.resize(2);
		g.nodes[0].id = 0;
		g.nodes[0].exits = {
		    {0, true, 0}, {M_PI / 2, true, -1}, {M_PI, true, -1}};
		g.nodes[1].id = 1;
		g.nodes[1].pose = TPose2D(4, 0, 0);
		g.nodes[1].exits = {{M_PI, true, 0}};
		TGvgEdge e;
		e.from = 0;
		e.to = 1;
		e.length = 4;
		e.polyline = {{0, 0}, {2, 0}, {4, 0}};
		e.relPose.mean = mrpt::poses::CPose2D(4, 0, 0);
		g.edges.push_back(e);
		for (int i = 0; i < 10; i++)
			s.push_back(sighting(0.01 * i, 0, {0, 90, 180}));
		for (int i = 0; i < newViews; i++)
			s.push_back(sighting(1 + 0.01 * i, 0.02, {178, 2, -89}));
	}
};
const auto retype = [](TMeetPoint& n)
{ n.degree = static_cast<uint32_t>(n.exits.size()); };
}  // namespace

TEST(seenJunctions, aJunctionSeenBesideANodeIsInsertedIntoItsEdge)
{
	TScene a(8);
	const auto c = addSeenJunctions(a.g, a.s, {}, {}, {}, retype);
	ASSERT_EQ(c.added, (std::vector<uint32_t>{2}));
	const auto& p = a.g.nodes[2];
	EXPECT_NEAR(p.pose.x, 1.035, 1e-9);
	EXPECT_EQ(p.degree, 3u);
	EXPECT_EQ(p.observations, 8u);
	EXPECT_EQ(a.g.edges[0].from, 2u);  // now from the new junction to node 1
	EXPECT_EQ(a.g.edges[1].from, 0u);  // and the link from node 0
	EXPECT_EQ(a.g.edges[1].to, 2u);
	EXPECT_EQ(a.g.countUnexploredExits(), 0u);
	// Seen in fewer than half as many views as node 0 (4 of 10): no.
	TScene b(4);
	EXPECT_TRUE(addSeenJunctions(b.g, b.s, {}, {}, {}, retype).added.empty());
	EXPECT_EQ(b.g.nodes.size(), 2u);
	// A branch the check refuses (unseen space that way): no.
	TScene d(8);
	const auto refuse = [](const TGvgGraph& g, uint32_t n, int k)
	{ return std::abs(g.nodes[n].exits[k].bearing + M_PI / 2) > 0.1; };
	EXPECT_TRUE(
	    addSeenJunctions(d.g, d.s, {}, refuse, {}, retype).added.empty());
	EXPECT_EQ(d.g.edges.size(), 1u);
	// Off.
	TSeenJunctionParams off;
	off.views = 0;
	TScene e(8);
	EXPECT_TRUE(addSeenJunctions(e.g, e.s, off, {}, {}, retype).added.empty());
}

TEST(seenJunctions, aBendSeenAsAJunctionGetsItsThirdBranch)
{
	TGvgGraph g;
	g.nodes.resize(1);
	g.nodes[0].exits = {{0, true, -1}, {M_PI, true, -1}};
	std::vector<TJunctionSighting> s;
	for (int i = 0; i < 6; i++)
		s.push_back(sighting(0.02, 0, {1, 179, 91}));
	TGvgGraph h = g;
	const auto c = addSeenJunctions(g, s, {}, {}, {}, retype);
	EXPECT_EQ(c.bends, (std::vector<uint32_t>{0}));
	ASSERT_EQ(g.nodes[0].exits.size(), 3u);
	EXPECT_NEAR(g.nodes[0].exits[2].bearing, DEG2RAD(91), 1e-9);
	EXPECT_TRUE(g.nodes[0].exits[2].explored);
	EXPECT_EQ(g.nodes[0].degree, 3u);
	// Refused (a pocket of the bend's disc): it stays a bend.
	const auto pocket = [](const TGvgGraph&, uint32_t, int) { return false; };
	EXPECT_TRUE(addSeenJunctions(h, s, {}, {}, pocket, retype).bends.empty());
	EXPECT_EQ(h.nodes[0].exits.size(), 2u);
}

TEST(seenJunctions, moveNodeKeepsWhatItsEdgesMeasured)
{
	// Node 0 at the origin facing +y, node 1 at (4, 0); edge 0 -> 1.
	TGvgGraph g;
	g.nodes.resize(2);
	g.nodes[0].id = 0;
	g.nodes[0].pose = TPose2D(0, 0, M_PI / 2);
	g.nodes[1].id = 1;
	g.nodes[1].pose = TPose2D(4, 0, 0);
	TGvgEdge e;
	e.from = 0;
	e.to = 1;
	e.polyline = {{0, 0}, {0, -4}};
	e.relPose.mean = mrpt::poses::CPose2D(0, -4, -M_PI / 2);
	g.edges = {e, e};
	std::swap(g.edges[1].from, g.edges[1].to);  // and 1 -> 0
	g.edges[1].relPose.mean = mrpt::poses::CPose2D(-4, 0, M_PI / 2);
	g.edges[1].polyline = {{0, 0}, {-4, 0}};
	moveNode(g, 0, TPose2D(0.5, 0.5, M_PI / 2));
	EXPECT_NEAR(g.nodes[0].pose.x, 0.5, 1e-12);
	EXPECT_NEAR(g.nodes[0].mapPose.y, 0.5, 1e-12);
	// Node 1 seen from the moved node: (3.5, -0.5) turned into its frame.
	EXPECT_NEAR(g.edges[0].relPose.mean.x(), -0.5, 1e-9);
	EXPECT_NEAR(g.edges[0].relPose.mean.y(), -3.5, 1e-9);
	EXPECT_NEAR(g.edges[0].polyline.back().x, -0.5, 1e-9);  // (4, 0) world
	EXPECT_NEAR(g.edges[0].polyline.back().y, -3.5, 1e-9);
	// The moved node seen from node 1; that edge's polyline is node 1's.
	EXPECT_NEAR(g.edges[1].relPose.mean.x(), -3.5, 1e-9);
	EXPECT_NEAR(g.edges[1].relPose.mean.y(), 0.5, 1e-9);
	EXPECT_NEAR(g.edges[1].relPose.mean.phi(), M_PI / 2, 1e-9);
	EXPECT_NEAR(g.edges[1].polyline.back().x, -4, 1e-12);
}

namespace
{
// Node 2 ("keep", at (0, 0.3)) and node 1 ("drop", 1.1 m south of it),
// joined by edge 1; drop's edges west to node 0 at (-3, 0) (edge 0) and
// south to node 3 at (0, -4) (edge 3), and a revisit edge 3 -> 1 with no
// exit (edge 2). Keep's exits: south (edge 1), east and west (no edge).
TGvgGraph mergeScene()
{
	TGvgGraph g;
	g.nodes.resize(4);
	const TPose2D poses[] = {{-3, 0, 0}, {0, -0.8, 0}, {0, 0.3, 0}, {0, -4, 0}};
	for (uint32_t i = 0; i < 4; i++)
	{
		g.nodes[i].id = i;
		g.nodes[i].pose = poses[i];
		g.nodes[i].visits = 1;
		g.nodes[i].type = gvgmap::laser::TMeetPointType::OpenSpace;
	}
	g.nodes[0].exits = {{0, true, 0}};
	g.nodes[1].exits = {
	    {M_PI, true, 0}, {M_PI / 2, true, 1}, {-M_PI / 2, true, 3}};
	g.nodes[2].exits = {{-M_PI / 2, true, 1}, {0, true, -1}, {M_PI, true, -1}};
	g.nodes[3].exits = {{M_PI / 2, true, 3}};
	const auto edge =
	    [&](uint32_t from, uint32_t to, std::vector<TPoint2D> polyline)
	{
		TGvgEdge e;
		e.id = static_cast<uint32_t>(g.edges.size());
		e.from = from;
		e.to = to;
		e.polyline = polyline;
		e.relPose.mean =
		    mrpt::poses::CPose2D(poses[to]) - mrpt::poses::CPose2D(poses[from]);
		g.edges.push_back(e);
	};
	edge(0, 1, {{0, 0}, {1.5, 0}, {3, -0.8}});
	edge(1, 2, {{0, 0}, {0, 1.1}});
	edge(3, 1, {{0, 0}, {0, 3.2}});
	g.edges.back().revisit = true;
	edge(1, 3, {{0, 0}, {0, -1.5}, {0, -3.2}});
	return g;
}
}  // namespace

TEST(seenJunctions, mergeNodesReattachesEdgesAndShiftsIds)
{
	TGvgGraph g = mergeScene();
	mergeNodes(g, 2, 1, DEG2RAD(45));
	ASSERT_EQ(g.nodes.size(), 3u);
	ASSERT_EQ(g.edges.size(), 3u);  // the edge between the two is gone
	for (uint32_t i = 0; i < 3; i++)
	{
		EXPECT_EQ(g.nodes[i].id, i);
		EXPECT_EQ(g.edges[i].id, i);
	}
	const auto& keep = g.nodes[1];  // was node 2
	EXPECT_NEAR(keep.pose.y, 0.3, 1e-12);
	EXPECT_EQ(keep.visits, 2u);
	// West: the edge from node 0, now ending at keep; south: the edge to
	// the old node 3 (now 2); east: still without an edge.
	ASSERT_EQ(keep.exits.size(), 3u);
	EXPECT_EQ(keep.exits[0].edge, 2);
	EXPECT_EQ(keep.exits[1].edge, -1);
	EXPECT_EQ(keep.exits[2].edge, 0);
	EXPECT_EQ(g.edges[0].from, 0u);
	EXPECT_EQ(g.edges[0].to, 1u);
	EXPECT_NEAR(g.edges[0].relPose.mean.x(), 3.0, 1e-9);
	EXPECT_NEAR(g.edges[0].relPose.mean.y(), 0.3, 1e-9);
	// The revisit edge (no exit) is re-attached too: 2 -> keep.
	EXPECT_EQ(g.edges[1].from, 2u);
	EXPECT_EQ(g.edges[1].to, 1u);
	EXPECT_NEAR(g.edges[1].relPose.mean.y(), 4.3, 1e-9);
	// keep -> old node 3, its polyline now in keep's frame.
	EXPECT_EQ(g.edges[2].from, 1u);
	EXPECT_EQ(g.edges[2].to, 2u);
	EXPECT_NEAR(g.edges[2].relPose.mean.y(), -4.3, 1e-9);
	EXPECT_NEAR(g.edges[2].polyline.front().y, -1.1, 1e-9);
	EXPECT_NEAR(g.edges[2].polyline.back().y, -4.3, 1e-9);
	EXPECT_EQ(g.nodes[2].exits[0].edge, 2);
	EXPECT_EQ(g.nodes[0].exits[0].edge, 0);
}

TEST(seenJunctions, aJunctionBesideOneSeenFarMoreIsMergedIntoIt)
{
	const auto views = [](int keep, int drop)
	{
		std::vector<TJunctionSighting> s;
		for (int i = 0; i < keep; i++)
			s.push_back(sighting(0.01 * (i % 5), 0.3, {-90, 0, 180}));
		for (int i = 0; i < drop; i++)
			s.push_back(sighting(0.01 * (i % 5), -0.8, {-90, 90, 180}));
		return s;
	};
	TGvgGraph g = mergeScene();
	const auto merged = mergeWeakJunctions(g, views(30, 8), {}, retype);
	ASSERT_EQ(merged.size(), 1u);
	EXPECT_NEAR(merged[0].y, -0.8, 1e-12);
	ASSERT_EQ(g.nodes.size(), 3u);
	EXPECT_EQ(g.nodes[1].degree, 3u);  // retyped
	// Seen under three times as often: both stay.
	TGvgGraph h = mergeScene();
	EXPECT_TRUE(mergeWeakJunctions(h, views(30, 12), {}, retype).empty());
	EXPECT_EQ(h.nodes.size(), 4u);
	// Corridor junctions: only within mergeAnyDistance (1.0 m; these are
	// 1.1 m apart), seen mergeAnyShare (5) times as often.
	TGvgGraph c = mergeScene();
	for (auto& n : c.nodes)
		n.type = gvgmap::laser::TMeetPointType::TJunctionLeft;
	EXPECT_TRUE(mergeWeakJunctions(c, views(40, 8), {}, retype).empty());
	TSeenJunctionParams wider;
	wider.mergeAnyDistance = 1.2;
	EXPECT_TRUE(mergeWeakJunctions(c, views(30, 8), wider, retype).empty());
	EXPECT_EQ(mergeWeakJunctions(c, views(40, 8), wider, retype).size(), 1u);
	EXPECT_EQ(c.nodes.size(), 3u);
	// Off.
	TSeenJunctionParams off;
	off.mergeShare = 0;
	off.mergeAnyShare = 0;
	TGvgGraph o = mergeScene();
	EXPECT_TRUE(mergeWeakJunctions(o, views(30, 8), off, retype).empty());
}

TEST(seenJunctions, oneJunctionRecordedTwiceIsMergedWhenItsBranchesAgree)
{
	// Intel's T at (30.8, 15.5) on seed 3: a node 0.6 m off with the same
	// three ways (west, north, south) as the one beside it, seen less.
	const auto scene = [](std::vector<TExit> upperExits)
	{
		TGvgGraph g = mergeScene();
		for (auto& n : g.nodes)
			n.type = gvgmap::laser::TMeetPointType::TJunctionLeft;
		g.nodes[2].pose.y = -0.2;  // 0.6 m north of node 1
		g.nodes[2].exits = upperExits;
		return g;
	};
	const auto views = [](int upper, int lower)
	{
		std::vector<TJunctionSighting> s;
		for (int i = 0; i < upper; i++)
			s.push_back(sighting(0.01 * (i % 5), -0.2, {-90, 90, 180}));
		for (int i = 0; i < lower; i++)
			s.push_back(sighting(0.01 * (i % 5), -0.8, {-90, 90, 180}));
		return s;
	};
	const std::vector<TExit> same = {
	    {-M_PI / 2, true, 1},
	    {M_PI / 2 + 0.3, true, -1},
	    {M_PI - 0.2, true, -1}};
	TGvgGraph g = scene(same);
	const auto merged = mergeWeakJunctions(g, views(12, 10), {}, retype);
	ASSERT_EQ(merged.size(), 1u);
	EXPECT_NEAR(merged[0].y, -0.8, 1e-12);  // the one seen less
	ASSERT_EQ(g.nodes.size(), 3u);
	EXPECT_NEAR(g.nodes[1].pose.y, -0.2, 1e-12);
	EXPECT_EQ(g.nodes[1].exits.size(), 3u);
	// Branches that disagree (east instead of north: two junctions side by
	// side), or the rule off: both stay.
	TGvgGraph other =
	    scene({{-M_PI / 2, true, 1}, {0, true, -1}, {M_PI - 0.2, true, -1}});
	EXPECT_TRUE(mergeWeakJunctions(other, views(12, 10), {}, retype).empty());
	EXPECT_EQ(other.nodes.size(), 4u);
	TSeenJunctionParams off;
	off.mergeSameShare = 0;
	TGvgGraph h = scene(same);
	EXPECT_TRUE(mergeWeakJunctions(h, views(12, 10), off, retype).empty());
	// Farther than mergeAnyDistance (1.0 m): both stay.
	TGvgGraph far = scene(same);
	far.nodes[2].pose.y = 0.3;
	EXPECT_TRUE(mergeWeakJunctions(far, views(12, 10), {}, retype).empty());
}

namespace
{
// A T junction node at the origin (exits east, north, west) whose edge
// goes straight east to a dead end `length` away.
TGvgGraph teeWithEdgeEast(double length)
{
	TGvgGraph g;
	g.nodes.resize(2);
	g.nodes[0].id = 0;
	g.nodes[0].pose = TPose2D(0, 0, 0);
	g.nodes[0].exits = {{0, true, 0}, {M_PI / 2, true, -1}, {M_PI, true, -1}};
	g.nodes[1].id = 1;
	g.nodes[1].pose = TPose2D(length, 0, 0);
	g.nodes[1].exits = {{M_PI, true, 0}};
	for (auto& n : g.nodes)
		n.type = gvgmap::laser::TMeetPointType::TJunctionLeft;
	TGvgEdge e;
	e.id = 0;
	e.from = 0;
	e.to = 1;
	e.length = length;
	e.polyline = {{0, 0}, {length / 2, 0}, {length, 0}};
	e.relPose.mean = mrpt::poses::CPose2D(length, 0, 0);
	g.edges.push_back(e);
	return g;
}
}  // namespace

TEST(seenJunctions, aJunctionBesideOneAddedIsJudgedFromIt)
{
	// Intel's hall fork: a T junction node A, its edge east; a junction J1
	// seen 1 m on (the same ways as A) and another, J2, 0.45 m north of J1
	// with other ways, seen most. J2's way back does not point at A, so it
	// is judged from J1 once J1 is added, in a second pass; it is nearer
	// than minDistance to J1 but as another junction, seen at least as
	// often as J1.
	const auto scene = [] { return teeWithEdgeEast(4); };
	const auto views = [](int j2)
	{
		std::vector<TJunctionSighting> s;
		for (int i = 0; i < 20; i++)
			s.push_back(sighting(0.01 * (i % 5), 0, {0, 90, 180}));
		for (int i = 0; i < 30; i++)
			s.push_back(sighting(1.0 + 0.01 * (i % 5), 0, {180, 0, 90}));
		for (int i = 0; i < j2; i++)
			s.push_back(sighting(1.0 + 0.01 * (i % 5), 0.45, {-90, 30, 150}));
		return s;
	};
	TGvgGraph g = scene();
	const auto c = addSeenJunctions(g, views(40), {}, {}, {}, retype);
	ASSERT_EQ(c.added.size(), 2u);
	ASSERT_EQ(g.nodes.size(), 4u);
	EXPECT_NEAR(g.nodes[2].pose.x, 1.02, 1e-9);  // J1, on the edge
	EXPECT_NEAR(g.nodes[2].pose.y, 0.0, 1e-9);
	EXPECT_NEAR(g.nodes[3].pose.y, 0.45, 1e-9);  // J2, beside J1
	EXPECT_EQ(g.edges[0].from, 2u);              // the edge now from J1
	// J2 seen less often than J1: only J1.
	TGvgGraph h = scene();
	EXPECT_EQ(
	    addSeenJunctions(h, views(25), {}, {}, {}, retype).added.size(), 1u);
	// J2 with J1's ways: the same junction, not added.
	auto same = views(40);
	for (auto& v : same)
		if (v.at.y > 0.4)
			v.branches = {M_PI, 0, M_PI / 2};
	TGvgGraph k = scene();
	EXPECT_EQ(addSeenJunctions(k, same, {}, {}, {}, retype).added.size(), 1u);
}

TEST(seenJunctions, aJunctionWhereTheRobotDroppedACandidateIsAddedFromFarther)
{
	// Intel's (26.4, 28.9) on seed 4: the robot drove past a junction
	// candidate without enough branch votes; its views lie 1.8 m from the
	// nearest node, beyond maxDistance, and are fewer than half of that
	// node's own.
	const auto scene = [] { return teeWithEdgeEast(5); };
	std::vector<TJunctionSighting> s;
	for (int i = 0; i < 100; i++)
		s.push_back(sighting(0.01 * (i % 5), 0, {0, 90, 180}));
	for (int i = 0; i < 30; i++)
		s.push_back(sighting(1.8 + 0.01 * (i % 5), 0, {180, 0, -90}));
	TGvgGraph g = scene();
	EXPECT_TRUE(addSeenJunctions(g, s, {}, {}, {}, retype).added.empty());
	const auto c = addSeenJunctions(g, s, {}, {}, {}, retype, {{1.9, 0.1}});
	ASSERT_EQ(c.added.size(), 1u);
	EXPECT_NEAR(g.nodes[c.added[0]].pose.x, 1.82, 1e-9);
	EXPECT_EQ(g.nodes[c.added[0]].exits.size(), 3u);
	// A candidate dropped elsewhere, or the bend check refusing the third
	// branch (a pocket): not added.
	TGvgGraph h = scene();
	EXPECT_TRUE(
	    addSeenJunctions(h, s, {}, {}, {}, retype, {{3.0, 0}}).added.empty());
	const auto no = [](const TGvgGraph&, uint32_t, int) { return false; };
	TGvgGraph k = scene();
	EXPECT_TRUE(
	    addSeenJunctions(k, s, {}, {}, no, retype, {{1.9, 0.1}}).added.empty());
	// Up to candidateMaxDistance (3 m) only.
	TSeenJunctionParams nearer;
	nearer.candidateMaxDistance = 1.7;
	TGvgGraph m = scene();
	EXPECT_TRUE(addSeenJunctions(m, s, nearer, {}, {}, retype, {{1.9, 0.1}})
	                .added.empty());
}
