#include <gtest/gtest.h>
#include <gvgmap/gvg/CGvgBuilder.h>
#include <gvgmap/gvg/openSpaces.h>
#include <gvgmap/laser/scanFilter.h>
#include <mrpt/math/wrap2pi.h>
#include <syntheticScan.h>

using namespace gvgmap;
using mrpt::math::TPoint2D;
using mrpt::math::TPose2D;

namespace
{
// Drives a world and feeds the builder; odometry = truth rotated by
// `yawDriftPerM` per metre travelled (a biased gyro). With `seen`, the
// scans also build that seen space, which the builder is given (as
// gvgmap-build does).
gvg::CGvgBuilder driveWorld(
    const std::vector<test::TWall>& world, const std::vector<TPoint2D>& wps,
    double yawDriftPerM = 0, double jumpAtX = 1e9,
    const gvg::TGvgBuilderOptions& opts = {},
    gvg::COpenSpaceMapper* seen = nullptr)
{
	bool jumped = false;
	gvg::CGvgBuilder b(opts);
	b.setSeenSpace(seen);
	double travelled = 0;
	mrpt::poses::CPose2D odo;
	std::optional<TPose2D> prev;
	for (const auto& p : test::drivePath(wps))
	{
		if (prev)
		{
			const mrpt::poses::CPose2D inc =
			    mrpt::poses::CPose2D(p) - mrpt::poses::CPose2D(*prev);
			travelled = inc.norm();
			odo = odo +
			      mrpt::poses::CPose2D(
			          inc.x(), inc.y(), inc.phi() + yawDriftPerM * travelled);
		}
		else
			odo = mrpt::poses::CPose2D(p);
		if (!jumped && p.x >= jumpAtX)
		{
			// Odometry glitch: the reported pose leaps 50 m sideways.
			odo = mrpt::poses::CPose2D(0, 50, 0) + odo;
			jumped = true;
		}
		prev = p;
		const auto scan = test::castScan(test::wallsInRobotFrame(world, p));
		const auto f = laser::filterScan(scan, {});
		const auto s = laser::segmentScan(f, {});
		const auto g = gvg::computeLocalGvg(f, s, {});
		gvg::TBuilderInput in;
		in.odometry = odo;
		in.localGvg = &g;
		in.truth = p;
		b.processScan(in);
		if (seen)
			seen->insertScan(scan, odo.asTPose());
	}
	return b;
}

gvg::CGvgBuilder driveLadder(
    const std::vector<TPoint2D>& wps, double yawDriftPerM = 0,
    double jumpAtX = 1e9, const gvg::TGvgBuilderOptions& opts = {})
{
	return driveWorld(test::ladderWorld(), wps, yawDriftPerM, jumpAtX, opts);
}

const gvg::TMeetPoint* nodeNear(
    const gvg::TGvgGraph& g, double x, double y, double r)
{
	for (const auto& n : g.nodes)
		if (std::hypot(n.truthPose.x - x, n.truthPose.y - y) < r)
			return &n;
	return nullptr;
}
/** Junction nodes (degree >= 3) whose true place is within r of (x, y). */
int junctionsNear(const gvg::CGvgBuilder& b, double x, double y, double r)
{
	int n = 0;
	for (const auto& m : b.graph().nodes)
		n += m.degree >= 3 &&
		     std::hypot(m.truthPose.x - x, m.truthPose.y - y) < r;
	return n;
}
}  // namespace

TEST(CGvgBuilder, ladderLoopClosesAtTheStartJunction)
{
	// Around the outer loop, then past the first junction again.
	const auto b =
	    driveLadder({{0, 0}, {20, 0}, {20, 10}, {0, 10}, {0, 0}, {14, 0}});
	const auto& g = b.graph();
	ASSERT_EQ(g.nodes.size(), 2u);
	const auto* t1 = nodeNear(g, 10, 0.25, 0.3);
	const auto* t2 = nodeNear(g, 10, 9.75, 0.3);
	ASSERT_TRUE(t1 && t2);
	EXPECT_EQ(t1->degree, 3u);
	EXPECT_EQ(t2->degree, 3u);
	EXPECT_EQ(t1->type, laser::TMeetPointType::TJunctionLeft);  // branch up
	EXPECT_EQ(t2->type, laser::TMeetPointType::TJunctionLeft);  // driving -x
	EXPECT_EQ(t1->visits, 2u);
	EXPECT_GE(b.revisits(), 1u);
	// Edges T1 -> T2 (around the right square) and T2 -> T1 (left square).
	ASSERT_EQ(g.edges.size(), 2u);
	EXPECT_NEAR(g.edges[0].length, 10 + 10 + 10 - 0.5, 1.0);
	EXPECT_TRUE(g.edges[1].revisit);
	// The rung was never driven: each junction has one unexplored exit.
	EXPECT_EQ(g.countUnexploredExits(), 2u);
}

TEST(CGvgBuilder, revisitRecognisedDespiteYawDrift)
{
	// 0.5 deg of heading error per metre: ~3 m of position error after
	// the 60 m loop; the gate and the exit alignment absorb it.
	const auto b = driveLadder(
	    {{0, 0}, {20, 0}, {20, 10}, {0, 10}, {0, 0}, {14, 0}},
	    0.5 * M_PI / 180 / 10);
	EXPECT_EQ(b.graph().nodes.size(), 2u);
	EXPECT_GE(b.revisits(), 1u);
}

TEST(CGvgBuilder, lookAlikeNeighboursAfterALongDriveAreTwoNodes)
{
	// A corridor 2 m wide along x with two dead-end branches north, 1.2 m
	// wide, at x = 20 and x = 22.5: two T junctions 2.5 m apart with the
	// same exits. The robot first drives 100 m to and fro west of them.
	std::vector<test::TWall> w = {
	    {{-1, -1}, {41, -1}},   {{41, -1}, {41, 1}},    {{-1, -1}, {-1, 1}},
	    {{-1, 1}, {19.4, 1}},   {{20.6, 1}, {21.9, 1}}, {{23.1, 1}, {41, 1}},
	    {{19.4, 1}, {19.4, 5}}, {{20.6, 1}, {20.6, 5}}, {{19.4, 5}, {20.6, 5}},
	    {{21.9, 1}, {21.9, 5}}, {{23.1, 1}, {23.1, 5}}, {{21.9, 5}, {23.1, 5}}};
	std::vector<TPoint2D> wps;
	for (int k = 0; k < 5; k++)
	{
		wps.emplace_back(2, 0);
		wps.emplace_back(12, 0);
	}
	wps.emplace_back(30, 0);
	const auto b = driveWorld(w, wps);
	const auto& g = b.graph();
	EXPECT_EQ(g.nodes.size(), 2u);
	EXPECT_TRUE(nodeNear(g, 20, 0, 0.3));
	EXPECT_TRUE(nodeNear(g, 22.5, 0, 0.3));
	// With a gate grown by 2 % of the travel (3 m here) the second is taken
	// for the first: one node.
	gvg::TGvgBuilderOptions wide;
	wide.revisit_gate = 1.0;
	wide.revisit_gate_per_m = 0.02;
	wide.revisit_gate_max = 4.0;
	EXPECT_EQ(driveWorld(w, wps, 0, 1e9, wide).graph().nodes.size(), 1u);
}

TEST(CGvgBuilder, aDeadEndIsALeafOfTheJunctionItWasReachedFrom)
{
	// A corridor 2 m wide along x, closed at both ends, with a branch
	// north at x = 10, 1.6 m wide, closed at y = 5: its dead end lies at
	// (10, 4.2). The robot drives to 0.7 m of it, back, and on east.
	const std::vector<test::TWall> w = {
	    {{-1, -1}, {31, -1}},   {{31, -1}, {31, 1}},  {{-1, -1}, {-1, 1}},
	    {{-1, 1}, {9.2, 1}},    {{10.8, 1}, {31, 1}}, {{9.2, 1}, {9.2, 5}},
	    {{10.8, 1}, {10.8, 5}}, {{9.2, 5}, {10.8, 5}}};
	const std::vector<TPoint2D> wps = {
	    {2, 0}, {10, 0}, {10, 3.5}, {10, 0}, {25, 0}};
	const auto b = driveWorld(w, wps);
	const auto& g = b.graph();
	ASSERT_EQ(g.nodes.size(), 2u);
	const auto* t = nodeNear(g, 10, 0, 0.3);
	const auto* d = nodeNear(g, 10, 4.2, 0.3);
	ASSERT_TRUE(t && d);
	EXPECT_EQ(t->degree, 3u);
	EXPECT_EQ(d->degree, 1u);
	EXPECT_EQ(d->type, laser::TMeetPointType::DeadEnd);
	// One edge, junction -> dead end; driving back out is no re-visit of
	// the junction, and the path goes on from it.
	ASSERT_EQ(g.edges.size(), 1u);
	EXPECT_EQ(g.edges[0].from, t->id);
	EXPECT_EQ(g.edges[0].to, d->id);
	EXPECT_NEAR(g.edges[0].relPose.mean.norm(), 4.2, 0.3);
	EXPECT_EQ(b.revisits(), 0u);
	EXPECT_EQ(b.anchorNode(), static_cast<int>(t->id));
	// The dead end's only exit, and the junction's way into the branch,
	// are explored.
	EXPECT_TRUE(d->exits.at(0).explored);
	const auto north = std::min_element(
	    t->exits.begin(), t->exits.end(),
	    [](const auto& a, const auto& b)
	    {
		    return std::abs(mrpt::math::wrapToPi(a.bearing - M_PI / 2)) <
		           std::abs(mrpt::math::wrapToPi(b.bearing - M_PI / 2));
	    });
	EXPECT_NEAR(mrpt::math::wrapToPi(north->bearing - M_PI / 2), 0, 0.3);
	EXPECT_TRUE(north->explored);
	// Without dead ends: the junction alone.
	gvg::TGvgBuilderOptions off;
	off.dead_end_distance = 0;
	EXPECT_EQ(driveWorld(w, wps, 0, 1e9, off).graph().nodes.size(), 1u);
}

TEST(CGvgBuilder, aBranchIntoAColumnsShadowIsNoJunction)
{
	// gvgmap's obstacle world without its box: a corridor 3 m wide, and a
	// column of radius 0.2 m 0.2 m from its north wall at x = 5. Seen from
	// the east, the Voronoi vertex equidistant to both walls and the
	// column, at (3.7, 0), has a branch into the column's shadow: open, so
	// an exit. Once the robot is near, the seen walls close that way.
	std::vector<test::TWall> w = {
	    {{0, -1.5}, {24, -1.5}},
	    {{0, 1.5}, {24, 1.5}},
	    {{0, -1.5}, {0, 1.5}},
	    {{24, -1.5}, {24, 1.5}}};
	for (int k = 0; k < 12; k++)
	{
		const double a0 = k * M_PI / 6, a1 = (k + 1) * M_PI / 6;
		w.push_back(
		    {{5 + 0.2 * std::cos(a0), 1.1 + 0.2 * std::sin(a0)},
		     {5 + 0.2 * std::cos(a1), 1.1 + 0.2 * std::sin(a1)}});
	}
	const std::vector<TPoint2D> wps = {{10, 0}, {1.5, 0}};
	const auto junctionsNearTheColumn = [](const gvg::CGvgBuilder& b)
	{ return junctionsNear(b, 5, 0, 2.0); };
	gvg::COpenSpaceMapper seen;
	const auto b = driveWorld(w, wps, 0, 1e9, {}, &seen);
	EXPECT_EQ(junctionsNearTheColumn(b), 0);
	// Without the check, a false junction.
	gvg::TGvgBuilderOptions off;
	off.closed_exit_reach = 0;
	gvg::COpenSpaceMapper seen2;
	EXPECT_GE(
	    junctionsNearTheColumn(driveWorld(w, wps, 0, 1e9, off, &seen2)), 1);
}

TEST(CGvgBuilder, finishDropsJunctionExitsTheWholeLogCloses)
{
	// A corridor 2 m wide along x, driven from the west past a way north
	// at x = 10-11.4 without taking it. The junction there is confirmed on
	// the way. Later views from inside the way (inserted into the seen
	// space before finish()) show a niche 1 m deep, or a side corridor.
	const auto junctionsAfterFinish = [](double depth, int& before)
	{
		const double x0 = 10, x1 = 11.4, y1 = 1 + depth;
		const std::vector<test::TWall> w = {
		    {{0, -1}, {24, -1}},  {{0, 1}, {x0, 1}},   {{x0, 1}, {x0, y1}},
		    {{x0, y1}, {x1, y1}}, {{x1, y1}, {x1, 1}}, {{x1, 1}, {24, 1}},
		    {{0, -1}, {0, 1}},    {{24, -1}, {24, 1}}};
		gvg::COpenSpaceMapper seen;
		auto b = driveWorld(w, {{1.5, 0}, {22, 0}}, 0, 1e9, {}, &seen);
		before = junctionsNear(b, 10.7, 0, 1.0);
		for (double yaw : {-M_PI / 2, 0.0, M_PI / 2, M_PI})
			for (int k = 0; k < 3; k++)  // a few views, as a robot stopping
				seen.insertScan(
				    test::castScan(
				        test::wallsInRobotFrame(w, TPose2D(10.7, 1.5, yaw))),
				    TPose2D(10.7 + 0.01 * k, 1.5, yaw));
		b.finish();
		return junctionsNear(b, 10.7, 0, 1.0);
	};
	int before = 0;
	EXPECT_EQ(junctionsAfterFinish(1.0, before), 0);  // the niche: a bend
	EXPECT_EQ(before, 1);
	EXPECT_EQ(junctionsAfterFinish(6.0, before), 1);  // a side corridor
	EXPECT_EQ(before, 1);
}

TEST(CGvgBuilder, odometryJumpBreaksThePath)
{
	// The drive of ladderLoopClosesAtTheStartJunction up to the second
	// junction; without the jump it gives the edge T1 -> T2 (checked
	// first, so this test can fail).
	const std::vector<TPoint2D> wps = {{0, 0}, {20, 0}, {20, 10}, {8, 10}};
	const auto ok = driveLadder(wps);
	ASSERT_EQ(ok.graph().nodes.size(), 2u);
	ASSERT_EQ(ok.graph().edges.size(), 1u);
	// A 50 m odometry jump on the way (at x = 15, after T1): no edge across.
	const auto b = driveLadder(wps, 0, 15);
	EXPECT_EQ(b.graph().nodes.size(), 2u);
	EXPECT_EQ(b.graph().edges.size(), 0u);
	EXPECT_EQ(b.anchorNode(), 1);  // the path restarted at T2
}

TEST(CGvgBuilder, seenJunctionsAddNothingWhereEveryJunctionIsANode)
{
	// The ladder's two T junctions are nodes: the junctions seen at the end
	// (seen_junction_views) find no other one; the map stays the same.
	const std::vector<TPoint2D> wps = {{0, 0},  {20, 0}, {20, 10},
	                                   {0, 10}, {0, 0},  {14, 0}};
	gvg::TGvgBuilderOptions o;
	o.seen_junction_views = 5;
	auto on = driveLadder(wps, 0, 1e9, o);
	auto off = driveLadder(wps);
	on.finish();
	off.finish();
	ASSERT_EQ(on.graph().nodes.size(), 2u);
	ASSERT_EQ(on.graph().edges.size(), off.graph().edges.size());
	for (size_t i = 0; i < 2; i++)
	{
		EXPECT_EQ(on.graph().nodes[i].pose, off.graph().nodes[i].pose);
		EXPECT_EQ(on.graph().nodes[i].degree, 3u);
	}
}
