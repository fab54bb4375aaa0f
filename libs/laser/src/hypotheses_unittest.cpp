#include <gtest/gtest.h>
#include <gvgmap/laser/events.h>
#include <gvgmap/laser/hypotheses.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/poses/CPose2D.h>
#include <syntheticSegments.h>

#include <cmath>

using gvgmap::laser::TCorridorEstimate;
using gvgmap::laser::TEndpointType;
using gvgmap::laser::TLineSegment;
using gvgmap::laser::TMeetPointHypothesis;
using gvgmap::laser::TMeetPointType;
using gvgmap::test::makeSegment;
using mrpt::math::TPoint2D;
using mrpt::poses::CPose2D;
using R = TEndpointType;

namespace
{

/** A scene of figure 1 drawn in the corridor (world) frame: corridor 2 m
 * wide along +x, walls at y = +-1, the robot at `pose`. Segments are only
 * the parts a laser at the robot would see. */
struct TScene
{
	CPose2D pose;
	std::vector<TLineSegment> segs;
	TCorridorEstimate corridor;

	explicit TScene(const CPose2D& p = CPose2D()) : pose(p)
	{
		corridor.valid = true;
		corridor.width = 2.0;
		corridor.offset = p.y();
		corridor.heading = -p.phi();
	}
	TPoint2D local(const TPoint2D& g) const
	{
		double lx, ly;
		pose.inverseComposePoint(g.x, g.y, lx, ly);
		return {lx, ly};
	}
	TScene& seg(
	    TPoint2D a, TPoint2D b, TEndpointType ea = R::Open,
	    TEndpointType eb = R::Open)
	{
		segs.push_back(makeSegment(local(a), local(b), ea, eb));
		return *this;
	}
	std::vector<TMeetPointHypothesis> run(
	    const gvgmap::laser::THypothesisOptions& opt = {}) const
	{
		const auto events = gvgmap::laser::detectWallEvents(
		    segs, corridor, gvgmap::laser::TEventOptions());
		return gvgmap::laser::generateHypotheses(segs, corridor, events, opt);
	}
};

void expectAt(
    const TScene& sc, const TMeetPointHypothesis& h, double gx, double gy)
{
	const TPoint2D p = sc.local({gx, gy});
	// Analytic meet-point within 0.15 m (the solver is exact: 1 cm here).
	EXPECT_NEAR(h.position.x, p.x, 0.01);
	EXPECT_NEAR(h.position.y, p.y, 0.01);
	EXPECT_NEAR(h.distance, p.norm(), 0.01);
	EXPECT_GT(h.confidence, 0.0);
	EXPECT_LE(h.confidence, 1.0);
}
}  // namespace

TEST(hypotheses, straightCorridorGivesOneStraight)
{
	TScene sc;
	sc.seg({0.3, 1}, {10, 1}).seg({0.3, -1}, {10, -1});
	const auto h = sc.run();
	ASSERT_EQ(h.size(), 1u);
	EXPECT_EQ(h[0].type, TMeetPointType::Straight);
	expectAt(sc, h[0], 6.0, 0.0);  // on the bisector at the lookahead
	EXPECT_DOUBLE_EQ(h[0].confidence, 1.0);
}

TEST(hypotheses, tJunctionRight)
{
	// Right wall stops at 4 m, a 2 m branch, resumes at 6 m; the far wall
	// of the branch is seen through the opening.
	TScene sc;
	sc.seg({0.3, 1}, {10, 1})
	    .seg({0.3, -1}, {4, -1})
	    .seg({6, -1}, {10, -1}, R::Real, R::Open)
	    .seg({6, -1.5}, {6, -1}, R::Occluded, R::Real);
	const auto h = sc.run();
	ASSERT_EQ(h.size(), 1u);
	EXPECT_EQ(h[0].type, TMeetPointType::TJunctionRight);
	// Equidistant to the left wall and both corners: s = 5, t = -g^2/(8w).
	expectAt(sc, h[0], 5.0, -0.25);
	EXPECT_DOUBLE_EQ(h[0].confidence, 1.0);
}

TEST(hypotheses, tJunctionLeft)
{
	TScene sc;
	sc.seg({0.3, -1}, {10, -1})
	    .seg({0.3, 1}, {4, 1})
	    .seg({6, 1}, {10, 1}, R::Real, R::Open)
	    .seg({6, 1.5}, {6, 1}, R::Occluded, R::Real);
	const auto h = sc.run();
	ASSERT_EQ(h.size(), 1u);
	EXPECT_EQ(h[0].type, TMeetPointType::TJunctionLeft);
	expectAt(sc, h[0], 5.0, 0.25);
}

TEST(hypotheses, tJunctionSeenFromARotatedOffsetRobot)
{
	TScene sc(CPose2D(0, 0.3, mrpt::DEG2RAD(10.0)));
	sc.seg({0.3, 1}, {10, 1})
	    .seg({0.3, -1}, {4, -1})
	    .seg({6, -1}, {10, -1}, R::Real, R::Open)
	    .seg({6, -1.5}, {6, -1}, R::Occluded, R::Real);
	const auto h = sc.run();
	ASSERT_EQ(h.size(), 1u);
	EXPECT_EQ(h[0].type, TMeetPointType::TJunctionRight);
	expectAt(sc, h[0], 5.0, -0.25);
}

TEST(hypotheses, tJunctionFromAWallEndAssumesTheCorridorWidth)
{
	// The left wall stops at 4 m and does not resume in sight.
	TScene sc;
	sc.seg({0.3, -1}, {10, -1}).seg({0.3, 1}, {4, 1}, R::Open, R::Real);
	const auto h = sc.run();
	ASSERT_EQ(h.size(), 1u);
	EXPECT_EQ(h[0].type, TMeetPointType::TJunctionLeft);
	expectAt(sc, h[0], 5.0, 0.25);  // branch assumed 2 m wide
	// Less evidence than a full discontinuity: one corner, no branch wall.
	EXPECT_NEAR(h[0].confidence, 0.2 + 0.8 * 2.0 / 3.0, 1e-9);
}

TEST(hypotheses, crossing)
{
	TScene sc;
	sc.seg({0.3, 1}, {4, 1})
	    .seg({6, 1}, {10, 1}, R::Real, R::Open)
	    .seg({6, 1.5}, {6, 1}, R::Occluded, R::Real)
	    .seg({0.3, -1}, {4, -1})
	    .seg({6, -1}, {10, -1}, R::Real, R::Open)
	    .seg({6, -1.5}, {6, -1}, R::Occluded, R::Real);
	const auto h = sc.run();
	ASSERT_EQ(h.size(), 1u);
	EXPECT_EQ(h[0].type, TMeetPointType::Crossing);
	expectAt(sc, h[0], 5.0, 0.0);  // centre of the four corners
	EXPECT_DOUBLE_EQ(h[0].confidence, 1.0);
}

TEST(hypotheses, turnLeft)
{
	// L turn: the left wall stops at 4 m, the right wall meets the front
	// wall of the new corridor at 6 m.
	TScene sc;
	sc.seg({0.3, 1}, {4, 1}, R::Open, R::Real)
	    .seg({0.3, -1}, {6, -1}, R::Open, R::Real)
	    .seg({6, -1}, {6, 1.5}, R::Real, R::Occluded);
	const auto h = sc.run();
	ASSERT_EQ(h.size(), 1u);
	EXPECT_EQ(h[0].type, TMeetPointType::TurnLeft);
	// Equidistant to the right wall (t = -1), the front wall (s = 6) and the
	// corner (4, 1): t^2 - 6t + 1 = 0, s = 5 - t.
	const double t = 3 - std::sqrt(8.0);
	expectAt(sc, h[0], 5 - t, t);
	EXPECT_DOUBLE_EQ(h[0].confidence, 1.0);
}

TEST(hypotheses, turnRight)
{
	TScene sc;
	sc.seg({0.3, -1}, {4, -1}, R::Open, R::Real)
	    .seg({0.3, 1}, {6, 1}, R::Open, R::Real)
	    .seg({6, 1}, {6, -1.5}, R::Real, R::Occluded);
	const auto h = sc.run();
	ASSERT_EQ(h.size(), 1u);
	EXPECT_EQ(h[0].type, TMeetPointType::TurnRight);
	const double t = 3 - std::sqrt(8.0);
	expectAt(sc, h[0], 5 - t, -t);
}

TEST(hypotheses, tJunctionEnd)
{
	// Both walls stop at 4 m, the far wall of the cross corridor at 6 m.
	TScene sc;
	sc.seg({0.3, 1}, {4, 1}, R::Open, R::Real)
	    .seg({0.3, -1}, {4, -1}, R::Open, R::Real)
	    .seg({6, -1.5}, {6, 1.5}, R::Occluded, R::Occluded);
	const auto h = sc.run();
	ASSERT_EQ(h.size(), 1u);
	EXPECT_EQ(h[0].type, TMeetPointType::TJunctionEnd);
	// Equidistant to the front wall and both corners: (6-s)^2 = (s-4)^2+1.
	expectAt(sc, h[0], 4.75, 0.0);
}

TEST(hypotheses, deadEnd)
{
	TScene sc;
	sc.seg({0.3, 1}, {4, 1}, R::Open, R::Real)
	    .seg({0.3, -1}, {4, -1}, R::Open, R::Real)
	    .seg({4, -1}, {4, 1}, R::Real, R::Real);
	const auto h = sc.run();
	ASSERT_EQ(h.size(), 1u);
	EXPECT_EQ(h[0].type, TMeetPointType::DeadEnd);
	expectAt(sc, h[0], 3.0, 0.0);  // f - w/2
	EXPECT_DOUBLE_EQ(h[0].confidence, 1.0);
}

TEST(hypotheses, openSpaceWhenBothWallsEndWithNothingAhead)
{
	// The corridor opens on a hall whose far wall is beyond the lookahead.
	TScene sc;
	sc.seg({0.3, 1}, {4, 1}, R::Open, R::Real)
	    .seg({0.3, -1}, {4, -1}, R::Open, R::Real)
	    .seg({12, -3}, {12, 3});
	const auto h = sc.run();
	ASSERT_EQ(h.size(), 1u);
	EXPECT_EQ(h[0].type, TMeetPointType::OpenSpace);
	expectAt(sc, h[0], 4.0, 0.0);  // the mouth of the corridor
}

TEST(hypotheses, openSpaceWhenTheCorridorWidens)
{
	// The left wall stops at 4 m; beyond it a wall 4 m to the left: 5 m wide.
	TScene sc;
	sc.seg({0.3, 1}, {4, 1}, R::Open, R::Real)
	    .seg({0.3, -1}, {10, -1})
	    .seg({6, 4}, {10, 4});
	const auto h = sc.run();
	ASSERT_EQ(h.size(), 1u);
	EXPECT_EQ(h[0].type, TMeetPointType::OpenSpace);
	expectAt(sc, h[0], 4.0, 0.0);
}

TEST(hypotheses, smallBoxIsAvoidable)
{
	TScene sc;
	sc.seg({0.3, 1}, {10, 1})
	    .seg({0.3, -1}, {10, -1})
	    .seg({4, -0.15}, {4, 0.15}, R::Occluded, R::Occluded);
	const auto h = sc.run();
	ASSERT_EQ(h.size(), 1u);
	EXPECT_EQ(h[0].type, TMeetPointType::ObstacleAvoidable);
	expectAt(sc, h[0], 3.0, 0.0);  // 1 m from both walls and the box
}

TEST(hypotheses, wideBoxIsBlocking)
{
	// A 1.6 m wide box at 4 m hides the walls beyond 5 m: those occluded
	// wall ends are not corridor events.
	TScene sc;
	sc.seg({0.3, 1}, {5, 1}, R::Open, R::Occluded)
	    .seg({0.3, -1}, {5, -1}, R::Open, R::Occluded)
	    .seg({4, -0.8}, {4, 0.8}, R::Occluded, R::Occluded);
	const auto h = sc.run();
	ASSERT_EQ(h.size(), 1u);
	EXPECT_EQ(h[0].type, TMeetPointType::ObstacleBlocking);
	expectAt(sc, h[0], 3.0, 0.0);
}

TEST(hypotheses, pillarOcclusionIsNotAJunction)
{
	// A 0.3 m pillar near the left wall hides it from 2.5 m to 4 m.
	TScene sc;
	sc.seg({0.3, 1}, {2.5, 1}, R::Open, R::Occluded)
	    .seg({4, 1}, {10, 1}, R::Open, R::Open)
	    .seg({0.3, -1}, {10, -1})
	    .seg({2, 0.5}, {2, 0.8}, R::Occluded, R::Occluded);
	const auto events = gvgmap::laser::detectWallEvents(
	    sc.segs, sc.corridor, gvgmap::laser::TEventOptions());
	ASSERT_EQ(events.size(), 1u);  // the occlusion looks like a gap...
	const auto h = sc.run();
	ASSERT_EQ(h.size(), 1u);  // ...but it is explained by the obstacle
	EXPECT_EQ(h[0].type, TMeetPointType::ObstacleAvoidable);
	// Equidistant to both walls (t = 0) and the pillar corner (2, 0.5).
	expectAt(sc, h[0], 2.0 - std::sqrt(0.75), 0.0);
}

TEST(hypotheses, equidistantPointSolver)
{
	using gvgmap::laser::TGvgObstacle;
	TPoint2D r;
	// Three points: the circumcentre.
	ASSERT_TRUE(gvgmap::laser::equidistantPoint(
	    {TGvgObstacle::point({0, 0}), TGvgObstacle::point({2, 0}),
	     TGvgObstacle::point({0, 2})},
	    {0.3, 0.2}, r));
	EXPECT_NEAR(r.x, 1.0, 1e-9);
	EXPECT_NEAR(r.y, 1.0, 1e-9);
	// Two parallel lines and a segment across.
	ASSERT_TRUE(gvgmap::laser::equidistantPoint(
	    {TGvgObstacle::line({0, 1}, {0, -1}),
	     TGvgObstacle::line({0, -1}, {0, 1}),
	     TGvgObstacle::segment({5, -1}, {5, 1})},
	    {1, 0}, r));
	EXPECT_NEAR(r.x, 4.0, 1e-9);
	EXPECT_NEAR(r.y, 0.0, 1e-9);
	// Too few obstacles.
	EXPECT_FALSE(gvgmap::laser::equidistantPoint(
	    {TGvgObstacle::point({0, 0})}, {1, 1}, r));
}

TEST(hypotheses, invalidCorridorGivesNothing)
{
	TScene sc;
	sc.seg({0.3, 1}, {10, 1}).seg({0.3, -1}, {10, -1});
	sc.corridor.valid = false;
	EXPECT_TRUE(sc.run().empty());
}

TEST(hypotheses, optionsRoundTripAndValidation)
{
	gvgmap::laser::THypothesisOptions o;
	o.front_wall_angle_tol = mrpt::DEG2RAD(25.0);
	o.robot_width_m = 0.6;
	mrpt::config::CConfigFileMemory saved;
	o.saveToConfigFile(saved, "hyp");
	// Through the ini text, as a user would read it.
	std::string txt;
	saved.getContent(txt);
	mrpt::config::CConfigFileMemory cfg(txt);
	EXPECT_NEAR(
	    cfg.read_double("hyp", "front_wall_angle_tol_deg", 0), 25.0, 1e-9);
	gvgmap::laser::THypothesisOptions o2;
	o2.loadFromConfigFile(cfg, "hyp");
	EXPECT_NEAR(o2.front_wall_angle_tol, mrpt::DEG2RAD(25.0), 1e-12);
	EXPECT_DOUBLE_EQ(o2.robot_width_m, 0.6);
	EXPECT_DOUBLE_EQ(o2.open_space_width_m, 4.0);
	cfg.write("hyp", "crossing_min_overlap", 1.5);
	EXPECT_ANY_THROW(o2.loadFromConfigFile(cfg, "hyp"));
}
