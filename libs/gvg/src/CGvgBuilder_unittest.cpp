#include <gtest/gtest.h>
#include <gvgmap/gvg/CGvgBuilder.h>
#include <gvgmap/laser/scanFilter.h>
#include <syntheticScan.h>

using namespace gvgmap;
using mrpt::math::TPoint2D;
using mrpt::math::TPose2D;

namespace
{
// Drives the ladder world and feeds the builder; odometry = truth rotated
// by `yawDriftPerM` per metre travelled (a biased gyro).
gvg::CGvgBuilder driveLadder(
    const std::vector<TPoint2D>& wps, double yawDriftPerM = 0)
{
	const auto world = test::ladderWorld();
	gvg::CGvgBuilder b;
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
	}
	return b;
}

const gvg::TMeetPoint* nodeNear(
    const gvg::TGvgGraph& g, double x, double y, double r)
{
	for (const auto& n : g.nodes)
		if (std::hypot(n.truthPose.x - x, n.truthPose.y - y) < r)
			return &n;
	return nullptr;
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

TEST(CGvgBuilder, odometryJumpBreaksThePath)
{
	gvg::CGvgBuilder b;
	gvg::TLocalGvg empty;
	gvg::TBuilderInput in;
	in.localGvg = &empty;
	in.odometry = mrpt::poses::CPose2D(0, 0, 0);
	b.processScan(in);
	in.odometry = mrpt::poses::CPose2D(50, 0, 0);
	b.processScan(in);
	EXPECT_EQ(b.anchorNode(), -1);
	EXPECT_EQ(b.graph().edges.size(), 0u);
}
