/* laser::CScanMatcher: the odometry prior keeps what the walls do not
 * constrain (along a corridor), the walls correct the rest. */
#include <gtest/gtest.h>
#include <gvgmap/laser/CScanMatcher.h>
#include <gvgmap/laser/segmentation.h>

#include <syntheticScan.h>

using gvgmap::laser::CScanMatcher;
using gvgmap::laser::TScanMatcherOptions;
using mrpt::math::TPose2D;
namespace test = gvgmap::test;

namespace
{
TScanMatcherOptions on()
{
	TScanMatcherOptions o;
	o.enabled = true;  // off by default (README, Results)
	return o;
}

// The corrected pose for a robot truly at `truth` whose odometry says
// `predicted`, after a first keyframe at `start` (exact).
TPose2D correct(
    const std::vector<test::TWall>& world, const TPose2D& start,
    const TPose2D& truth, const TPose2D& predicted, CScanMatcher& m)
{
	auto keyframe = [&](const TPose2D& at, const TPose2D& pred)
	{
		const auto scan = test::castScan(
		    test::wallsInRobotFrame(world, at), 361, M_PI, true, {}, 0.01);
		const auto fs = gvgmap::laser::filterScan(scan, {});
		EXPECT_TRUE(m.due(pred));
		return m.update(fs, gvgmap::laser::segmentScan(fs, {}), pred);
	};
	keyframe(start, start);
	return keyframe(truth, predicted);
}
}  // namespace

TEST(CScanMatcher, aCorridorCorrectsOnlyAcrossItsWalls)
{
	// Walls y = +-1, longer than the range: nothing tells the motion along.
	const std::vector<test::TWall> corridor{
	    {{-30, -1}, {30, -1}}, {{-30, 1}, {30, 1}}};
	CScanMatcher m(on());
	const TPose2D truth(0.3, 0, 0), predicted(0.25, 0.07, 0);
	const auto p = correct(corridor, {0, 0, 0}, truth, predicted, m);
	EXPECT_NEAR(p.y, 0.0, 0.01);    // across: the walls
	EXPECT_NEAR(p.x, 0.25, 0.005);  // along: the odometry, not "no motion"
	EXPECT_NEAR(p.phi, 0.0, 1e-6);  // heading held (CWallHeading's)
	EXPECT_EQ(m.accepted(), 1u);
}

TEST(CScanMatcher, aRoomCorrectsBothWays)
{
	const auto room = test::box(0, 0, 8, 6);
	CScanMatcher m(on());
	const TPose2D truth(4.3, 3, 0), predicted(4.24, 3.06, 0);
	const auto p = correct(room, {4, 3, 0}, truth, predicted, m);
	EXPECT_NEAR(p.x, truth.x, 0.01);
	EXPECT_NEAR(p.y, truth.y, 0.01);
	EXPECT_GT(m.mapSize(), 300u);  // the walls ahead, one return per 5 cm
}

TEST(CScanMatcher, aCorrectionBeyondThePriorIsRejected)
{
	// 0.5 m off after 0.3 m driven: more than the odometry drifts, a wall
	// paired with the wrong one; the prediction is kept.
	const auto room = test::box(0, 0, 8, 6);
	CScanMatcher m(on());
	const TPose2D predicted(4.3, 3.25, 0);
	const auto p = correct(room, {4, 3, 0}, {4.3, 3.0, 0}, predicted, m);
	EXPECT_EQ(p.x, predicted.x);
	EXPECT_EQ(p.y, predicted.y);
	EXPECT_EQ(m.rejected(), 1u);
}

TEST(CScanMatcher, offMeansNoKeyframe)
{
	TScanMatcherOptions o;
	o.enabled = false;
	EXPECT_FALSE(CScanMatcher(o).due({0, 0, 0}));
}
