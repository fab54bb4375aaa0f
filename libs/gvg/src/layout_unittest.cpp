#include <gtest/gtest.h>
#include <gvgmap/gvg/layout.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/core/bits_math.h>

#include <cmath>

using gvgmap::gvg::TGvgEdge;
using gvgmap::gvg::TGvgGraph;
using mrpt::poses::CPose2D;

namespace
{
mrpt::math::CMatrixDouble33 diagCov(double sxy, double sphi)
{
	mrpt::math::CMatrixDouble33 c;
	c.setZero();
	c(0, 0) = c(1, 1) = sxy * sxy;
	c(2, 2) = sphi * sphi;
	return c;
}

void addNode(TGvgGraph& g, const mrpt::math::TPose2D& odom)
{
	gvgmap::gvg::TMeetPoint n;
	n.id = static_cast<uint32_t>(g.nodes.size());
	n.pose = odom;
	g.nodes.push_back(n);
}

void addEdge(
    TGvgGraph& g, uint32_t from, uint32_t to, const CPose2D& rel,
    bool revisit = false, double sxy = 0.1, double sphi = 0.05)
{
	TGvgEdge e;
	e.id = static_cast<uint32_t>(g.edges.size());
	e.from = from;
	e.to = to;
	e.relPose = mrpt::poses::CPosePDFGaussian(rel, diagCov(sxy, sphi));
	e.revisit = revisit;
	g.edges.push_back(e);
}

CPose2D mapPose(const TGvgGraph& g, uint32_t id)
{
	return CPose2D(g.nodes[id].mapPose);
}
}  // namespace

// Square corridor loop, side 4 m, each odometry turn over-estimated by 3 deg;
// the re-visit of node 0 from node 3 closes the loop.
TEST(GvgLayout, SquareLoopClosesBiasedOdometry)
{
	const double L = 4.0;
	const CPose2D odomStep(L, 0, mrpt::DEG2RAD(93.0));
	const CPose2D trueStep(L, 0, mrpt::DEG2RAD(90.0));

	TGvgGraph g;
	CPose2D odom;
	for (int i = 0; i < 4; i++)
	{
		addNode(g, odom.asTPose());
		odom = odom + odomStep;
	}
	for (uint32_t i = 0; i < 3; i++)
		addEdge(g, i, i + 1, odomStep, false, 0.1, mrpt::DEG2RAD(3.0));
	addEdge(g, 3, 0, trueStep, true, 0.05, mrpt::DEG2RAD(1.0));

	const auto closureResidual = [&](const TGvgGraph& gg, bool useMap)
	{
		const CPose2D p3 = useMap ? mapPose(gg, 3) : CPose2D(gg.nodes[3].pose);
		const CPose2D p0 = useMap ? mapPose(gg, 0) : CPose2D(gg.nodes[0].pose);
		const CPose2D r = (p0 - p3) - trueStep;
		return std::hypot(r.x(), r.y());
	};
	// Dead reckoning alone misses the loop by far.
	ASSERT_GT(closureResidual(g, false), 0.5);

	gvgmap::gvg::optimizeLayout(g);

	EXPECT_LT(closureResidual(g, true), 0.05);
	const double truth[4][2] = {{0, 0}, {L, 0}, {L, L}, {0, L}};
	for (uint32_t i = 0; i < 4; i++)
	{
		const auto& p = g.nodes[i].mapPose;
		EXPECT_LT(std::hypot(p.x - truth[i][0], p.y - truth[i][1]), 0.2)
		    << "node " << i << " at " << p.asString();
	}
	// The root is fixed at its odometry pose.
	EXPECT_EQ(g.nodes[0].mapPose, g.nodes[0].pose);
}

TEST(GvgLayout, TreeKeepsComposedPoses)
{
	TGvgGraph g;
	const mrpt::math::TPose2D rootPose(1.0, 2.0, 0.3);
	addNode(g, rootPose);
	for (int i = 0; i < 4; i++)
		addNode(g, {100.0 + i, -5.0, 0.0});  // odometry must not matter
	const CPose2D a(2.0, 0.1, 0.5), b(3.0, -0.2, -1.2), c(1.5, 0.7, 2.0),
	    d(0.8, -1.1, 3.0);
	addEdge(g, 0, 1, a);
	addEdge(g, 1, 2, b);
	addEdge(g, 3, 1, c);  // points towards the root
	addEdge(g, 1, 4, d);

	gvgmap::gvg::optimizeLayout(g);

	const CPose2D p0(rootPose);
	const CPose2D p1 = p0 + a;
	const CPose2D p2 = p1 + b;
	const CPose2D p3 = p1 + (CPose2D() - c);
	const CPose2D p4 = p1 + d;
	const CPose2D expected[5] = {p0, p1, p2, p3, p4};
	for (uint32_t i = 0; i < 5; i++)
	{
		EXPECT_DOUBLE_EQ(g.nodes[i].mapPose.x, expected[i].x()) << i;
		EXPECT_DOUBLE_EQ(g.nodes[i].mapPose.y, expected[i].y()) << i;
		EXPECT_DOUBLE_EQ(g.nodes[i].mapPose.phi, expected[i].phi()) << i;
	}
}

// A tree whose first node is a dead end (degree 1): with anchor_at_junction
// the junction keeps its odometry pose and the dead end is placed from it.
TEST(GvgLayout, AnchorAtTheFirstJunction)
{
	TGvgGraph g;
	addNode(g, {0.0, 0.0, 0.0});  // dead end, seen 0.4 m off
	addNode(g, {5.0, 1.0, 0.2});  // junction
	addNode(g, {9.0, 1.0, 0.0});  // junction
	g.nodes[0].degree = 1;
	g.nodes[1].degree = g.nodes[2].degree = 3;
	const CPose2D a(4.6, 1.0, 0.2), b(4.0, -0.8, -0.2);
	addEdge(g, 0, 1, a);
	addEdge(g, 1, 2, b);

	gvgmap::gvg::optimizeLayout(g);
	EXPECT_DOUBLE_EQ(g.nodes[0].mapPose.x, 0.0);
	EXPECT_NEAR(g.nodes[1].mapPose.x, 4.6, 1e-9);

	gvgmap::gvg::TLayoutOptions o;
	o.anchor_at_junction = true;
	gvgmap::gvg::optimizeLayout(g, o);
	const CPose2D p1(g.nodes[1].pose);
	EXPECT_DOUBLE_EQ(g.nodes[1].mapPose.x, 5.0);
	EXPECT_DOUBLE_EQ(g.nodes[1].mapPose.y, 1.0);
	const CPose2D p0 = p1 + (CPose2D() - a), p2 = p1 + b;
	EXPECT_NEAR(g.nodes[0].mapPose.x, p0.x(), 1e-9);
	EXPECT_NEAR(g.nodes[0].mapPose.y, p0.y(), 1e-9);
	EXPECT_NEAR(g.nodes[2].mapPose.x, p2.x(), 1e-9);
	EXPECT_NEAR(g.nodes[2].mapPose.y, p2.y(), 1e-9);
}

// A node reachable only through a revisit edge is still placed, by walking
// that edge backwards.
TEST(GvgLayout, RevisitOnlyNodeIsPlaced)
{
	TGvgGraph g;
	for (int i = 0; i < 3; i++)
		addNode(g, {0, 0, 0});
	const CPose2D a(5.0, 0.0, 1.0), r(2.0, 1.0, -0.5);
	addEdge(g, 0, 1, a);
	addEdge(g, 2, 1, r, true);
	gvgmap::gvg::optimizeLayout(g);
	const CPose2D p2 = a + (CPose2D() - r);
	EXPECT_NEAR(g.nodes[2].mapPose.x, p2.x(), 1e-12);
	EXPECT_NEAR(g.nodes[2].mapPose.y, p2.y(), 1e-12);
	EXPECT_NEAR(g.nodes[2].mapPose.phi, p2.phi(), 1e-12);
}

TEST(GvgLayout, ComponentsAreIndependent)
{
	TGvgGraph g;
	addNode(g, {0, 0, 0});
	addNode(g, {3, 0, 0});
	addNode(g, {3, 3, 0});
	const mrpt::math::TPose2D root2(10.0, 10.0, 1.0);
	addNode(g, root2);
	addNode(g, {0, 0, 0});
	const mrpt::math::TPose2D lonely(-4.0, 7.0, -2.0);
	addNode(g, lonely);
	// Inconsistent triangle: the optimiser has work to do in component 1.
	addEdge(g, 0, 1, CPose2D(3.0, 0.0, M_PI / 2));
	addEdge(g, 1, 2, CPose2D(3.0, 0.0, M_PI / 2));
	addEdge(g, 2, 0, CPose2D(4.0, 0.3, 3 * M_PI / 4));
	const CPose2D e34(2.0, 0.5, 0.25);
	addEdge(g, 3, 4, e34);

	gvgmap::gvg::optimizeLayout(g);

	EXPECT_EQ(g.nodes[0].mapPose, g.nodes[0].pose);
	EXPECT_EQ(g.nodes[3].mapPose, root2);
	const CPose2D p4 = CPose2D(root2) + e34;
	EXPECT_DOUBLE_EQ(g.nodes[4].mapPose.x, p4.x());
	EXPECT_DOUBLE_EQ(g.nodes[4].mapPose.y, p4.y());
	EXPECT_DOUBLE_EQ(g.nodes[4].mapPose.phi, p4.phi());
	EXPECT_EQ(g.nodes[5].mapPose, lonely);
	// Component 1 was actually optimised: node 2 moved off dead reckoning.
	const CPose2D dr =
	    CPose2D(3.0, 0.0, M_PI / 2) + CPose2D(3.0, 0.0, M_PI / 2);
	EXPECT_GT(
	    std::hypot(
	        g.nodes[2].mapPose.x - dr.x(), g.nodes[2].mapPose.y - dr.y()),
	    1e-3);
}

TEST(GvgLayout, SelfLoopIsIgnored)
{
	TGvgGraph g;
	addNode(g, {0, 0, 0});
	addNode(g, {0, 0, 0});
	const CPose2D a(1.0, 2.0, 0.4);
	addEdge(g, 0, 1, a);
	addEdge(g, 1, 1, CPose2D(0.3, 0.0, 0.1));
	gvgmap::gvg::optimizeLayout(g);
	EXPECT_DOUBLE_EQ(g.nodes[1].mapPose.x, a.x());
	EXPECT_DOUBLE_EQ(g.nodes[1].mapPose.y, a.y());
	EXPECT_DOUBLE_EQ(g.nodes[1].mapPose.phi, a.phi());
}

TEST(GvgLayout, BadGraphThrows)
{
	TGvgGraph g;
	addNode(g, {0, 0, 0});
	addEdge(g, 0, 7, CPose2D(1, 0, 0));
	EXPECT_THROW(gvgmap::gvg::optimizeLayout(g), std::invalid_argument);
	TGvgGraph h;
	addNode(h, {0, 0, 0});
	h.nodes[0].id = 3;
	EXPECT_THROW(gvgmap::gvg::optimizeLayout(h), std::invalid_argument);
}

TEST(GvgLayout, InformationForm)
{
	mrpt::poses::CPosePDFGaussian p(CPose2D(1, 2, 0.5), diagCov(0.2, 0.1));
	p.cov(0, 1) = p.cov(1, 0) = 0.01;
	const auto inf = gvgmap::gvg::toInformationForm(p);
	EXPECT_EQ(inf.mean, p.mean);
	const mrpt::math::CMatrixDouble33 I = p.cov * inf.cov_inv;
	for (int r = 0; r < 3; r++)
		for (int c = 0; c < 3; c++)
			EXPECT_NEAR(I(r, c), r == c ? 1.0 : 0.0, 1e-9);

	// Zero covariance: floored, finite and stiff.
	const auto stiff = gvgmap::gvg::toInformationForm(
	    mrpt::poses::CPosePDFGaussian(CPose2D(1, 0, 0)));
	for (int r = 0; r < 3; r++)
		EXPECT_NEAR(stiff.cov_inv(r, r), 1.0 / gvgmap::gvg::kMinVariance, 1e-3);

	p.cov(2, 2) = std::nan("");
	EXPECT_THROW(gvgmap::gvg::toInformationForm(p), std::invalid_argument);
}

TEST(GvgLayout, PoseGraphMirrorsGvg)
{
	TGvgGraph g;
	addNode(g, {0, 0, 0});
	addNode(g, {1, 0, 0});
	g.nodes[1].mapPose = {1.5, -0.5, 0.25};
	addEdge(g, 0, 1, CPose2D(1.5, -0.5, 0.25), false, 0.5, 0.1);
	addEdge(g, 1, 0, CPose2D(-1.5, 0.5, -0.25), true);
	const auto pg = gvgmap::gvg::toPoseGraph(g);
	ASSERT_EQ(pg.nodes.size(), 2u);
	ASSERT_EQ(pg.edges.size(), 2u);
	EXPECT_EQ(pg.root, 0u);
	EXPECT_DOUBLE_EQ(pg.nodes.at(1).x(), 1.5);
	EXPECT_DOUBLE_EQ(pg.nodes.at(1).phi(), 0.25);
	const auto& e01 = pg.edges.find({0, 1})->second;
	EXPECT_NEAR(e01.cov_inv(0, 0), 1.0 / 0.25, 1e-9);
	EXPECT_NEAR(e01.cov_inv(2, 2), 1.0 / 0.01, 1e-6);
}

TEST(GvgLayout, OptionsLoadAndValidate)
{
	gvgmap::gvg::TLayoutOptions o;
	EXPECT_EQ(o.max_iterations, 100);
	mrpt::config::CConfigFileMemory cfg("[layout]\nmax_iterations = 25\n");
	o.loadFromConfigFile(cfg, "layout");
	EXPECT_EQ(o.max_iterations, 25);

	mrpt::config::CConfigFileMemory out;
	o.saveToConfigFile(out, "layout");
	// Parse the written text back, as an .ini regenerated from code would be.
	std::string text;
	out.getContent(text);
	const mrpt::config::CConfigFileMemory reread(text);
	EXPECT_EQ(reread.read_int("layout", "max_iterations", 0), 25);

	mrpt::config::CConfigFileMemory bad("[layout]\nmax_iterations = 0\n");
	EXPECT_ANY_THROW(o.loadFromConfigFile(bad, "layout"));
}

// A robot that re-localises on-line placed the nodes of a 4 x 4 m square
// right; the edges agree, but one zero-length edge (a node taken for
// another) joins two nodes 4 m apart. The priors and the reweighting keep
// the square; plain least squares bends it.
TEST(GvgLayout, PriorsAndReweightingResistABadEdge)
{
	TGvgGraph g;
	const std::vector<mrpt::math::TPose2D> square{
	    {0, 0, 0}, {4, 0, M_PI / 2}, {4, 4, M_PI}, {0, 4, -M_PI / 2}};
	for (const auto& p : square)
		addNode(g, p);
	for (uint32_t i = 0; i < 4; i++)
		addEdge(
		    g, i, (i + 1) % 4,
		    CPose2D(square[(i + 1) % 4]) - CPose2D(square[i]), false, 0.13,
		    mrpt::DEG2RAD(1.0));
	addEdge(g, 1, 3, CPose2D(0, 0, M_PI), false, 0.05, mrpt::DEG2RAD(0.5));
	auto worst = [&](const TGvgGraph& h)
	{
		double e = 0;
		for (uint32_t i = 0; i < 4; i++)
			e = std::max(
			    e,
			    (mapPose(h, i).translation() - CPose2D(square[i]).translation())
			        .norm());
		return e;
	};
	TGvgGraph plain = g;
	gvgmap::gvg::optimizeLayout(plain);
	EXPECT_GT(worst(plain), 1.0);
	gvgmap::gvg::TLayoutOptions o;
	o.prior_sigma = 0.3;
	o.robust_rounds = 5;
	gvgmap::gvg::optimizeLayout(g, o);
	EXPECT_LT(worst(g), 0.25);
	// The root stays put.
	EXPECT_NEAR(mapPose(g, 0).x(), 0, 1e-9);
	EXPECT_NEAR(mapPose(g, 0).y(), 0, 1e-9);
}
