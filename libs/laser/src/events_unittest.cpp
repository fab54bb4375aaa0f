#include <gtest/gtest.h>
#include <gvgmap/laser/events.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/poses/CPose2D.h>
#include <syntheticSegments.h>

#include <cmath>

using gvgmap::laser::detectWallEvents;
using gvgmap::laser::TCorridorEstimate;
using gvgmap::laser::TEndpointType;
using gvgmap::laser::TEventOptions;
using gvgmap::laser::TLineSegment;
using gvgmap::laser::TWallEventKind;
using gvgmap::test::makeSegment;
using mrpt::math::TPoint2D;
using mrpt::poses::CPose2D;

namespace
{

/** Corridor 2 m wide along the world x axis; the robot at `pose`. */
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
	TPoint2D local(double gx, double gy) const
	{
		double lx, ly;
		pose.inverseComposePoint(gx, gy, lx, ly);
		return {lx, ly};
	}
	/** Wall piece from along s0 to s1 at world lateral y. */
	TScene& wall(
	    double y, double s0, double s1, TEndpointType e0 = TEndpointType::Open,
	    TEndpointType e1 = TEndpointType::Open)
	{
		segs.push_back(makeSegment(local(s0, y), local(s1, y), e0, e1));
		return *this;
	}
	TScene& seg(TPoint2D a, TPoint2D b)
	{
		segs.push_back(makeSegment(local(a.x, a.y), local(b.x, b.y)));
		return *this;
	}
};
}  // namespace

TEST(events, gapOnTheLeftIsOneDiscontinuity)
{
	TScene sc;
	sc.wall(1, 0.3, 3.0).wall(1, 4.5, 10.0).wall(-1, 0.3, 10.0);
	const auto ev = detectWallEvents(sc.segs, sc.corridor, TEventOptions());
	ASSERT_EQ(ev.size(), 1u);
	EXPECT_EQ(ev[0].kind, TWallEventKind::Discontinuity);
	EXPECT_EQ(ev[0].side, +1);
	EXPECT_NEAR(ev[0].along, 3.0, 0.05);
	EXPECT_NEAR(ev[0].gap, 1.5, 0.05);
	EXPECT_NEAR(ev[0].position.x, 3.0, 1e-9);
	EXPECT_NEAR(ev[0].position.y, 1.0, 1e-9);
	EXPECT_NEAR(ev[0].resume.x, 4.5, 1e-9);
	EXPECT_NEAR(ev[0].resume.y, 1.0, 1e-9);
}

TEST(events, gapSeenFromARotatedOffsetRobot)
{
	// Robot 0.3 m left of the bisector, yawed 10 deg: same events.
	TScene sc(CPose2D(0, 0.3, mrpt::DEG2RAD(10.0)));
	sc.wall(1, 0.3, 8.0).wall(-1, 0.3, 3.0).wall(-1, 4.5, 10.0);
	const auto ev = detectWallEvents(sc.segs, sc.corridor, TEventOptions());
	ASSERT_EQ(ev.size(), 1u);
	EXPECT_EQ(ev[0].kind, TWallEventKind::Discontinuity);
	EXPECT_EQ(ev[0].side, -1);
	EXPECT_NEAR(ev[0].along, 3.0, 0.05);
	EXPECT_NEAR(ev[0].gap, 1.5, 0.05);
	const TPoint2D expected = sc.local(3.0, -1.0);
	EXPECT_NEAR(ev[0].position.x, expected.x, 1e-9);
	EXPECT_NEAR(ev[0].position.y, expected.y, 1e-9);
}

TEST(events, wallEndingOnARealCornerIsAnEnd)
{
	TScene sc;
	sc.wall(1, 0.3, 4.0, TEndpointType::Open, TEndpointType::Real)
	    .wall(-1, 0.3, 10.0);
	const auto ev = detectWallEvents(sc.segs, sc.corridor, TEventOptions());
	ASSERT_EQ(ev.size(), 1u);
	EXPECT_EQ(ev[0].kind, TWallEventKind::End);
	EXPECT_EQ(ev[0].side, +1);
	EXPECT_NEAR(ev[0].along, 4.0, 1e-9);
	EXPECT_NEAR(ev[0].position.x, 4.0, 1e-9);
	EXPECT_NEAR(ev[0].position.y, 1.0, 1e-9);
}

TEST(events, occludedEndIsAnEnd)
{
	TScene sc;
	sc.wall(1, 0.3, 10.0)
	    .wall(-1, 0.3, 4.0, TEndpointType::Open, TEndpointType::Occluded);
	const auto ev = detectWallEvents(sc.segs, sc.corridor, TEventOptions());
	ASSERT_EQ(ev.size(), 1u);
	EXPECT_EQ(ev[0].kind, TWallEventKind::End);
	EXPECT_EQ(ev[0].side, -1);
	EXPECT_NEAR(ev[0].along, 4.0, 1e-9);
}

TEST(events, openEndIsNotAnEnd)
{
	TScene sc;
	sc.wall(1, 0.3, 4.0, TEndpointType::Open, TEndpointType::Open)
	    .wall(-1, 0.3, 10.0);
	EXPECT_TRUE(
	    detectWallEvents(sc.segs, sc.corridor, TEventOptions()).empty());
}

TEST(events, openEndSeenThroughIsAnEnd)
{
	// Left wall stops at (4, 1); the beam just past it hits a wall at 6 m on
	// the same bearing: the laser saw beyond the wall end.
	TScene sc;
	sc.wall(1, 0.3, 4.0).wall(-1, 0.3, 10.0).seg({6, 1.5}, {6, 4});
	TEventOptions opt;
	auto ev = detectWallEvents(sc.segs, sc.corridor, opt);
	ASSERT_EQ(ev.size(), 1u);
	EXPECT_EQ(ev[0].kind, TWallEventKind::End);
	EXPECT_EQ(ev[0].side, +1);
	EXPECT_NEAR(ev[0].along, 4.0, 1e-9);
	opt.infer_end_from_see_through = false;
	EXPECT_TRUE(detectWallEvents(sc.segs, sc.corridor, opt).empty());
}

TEST(events, smallGapIsNoEvent)
{
	TScene sc;
	sc.wall(1, 0.3, 3.0).wall(1, 3.4, 10.0).wall(-1, 0.3, 10.0);
	EXPECT_TRUE(
	    detectWallEvents(sc.segs, sc.corridor, TEventOptions()).empty());
}

TEST(events, eventsBeyondTheLookaheadAreIgnored)
{
	TScene sc;
	sc.wall(1, 0.3, 7.0)
	    .wall(1, 8.0, 12.0)
	    .wall(-1, 0.3, 6.5, TEndpointType::Open, TEndpointType::Real);
	EXPECT_TRUE(
	    detectWallEvents(sc.segs, sc.corridor, TEventOptions()).empty());
}

TEST(events, gapAndEndOnTheSameWall)
{
	// A door at 2-3 m, then the wall ends at 5 m. Pieces of other objects
	// (a perpendicular wall, a parallel segment 0.5 m inside) are ignored.
	TScene sc;
	sc.wall(1, 0.3, 2.0)
	    .wall(1, 3.0, 5.0, TEndpointType::Real, TEndpointType::Real)
	    .wall(-1, 0.3, 10.0)
	    .seg({2.2, 0.5}, {2.8, 0.5})
	    .seg({7, -1}, {7, 1});
	const auto ev = detectWallEvents(sc.segs, sc.corridor, TEventOptions());
	ASSERT_EQ(ev.size(), 2u);
	EXPECT_EQ(ev[0].kind, TWallEventKind::Discontinuity);
	EXPECT_NEAR(ev[0].along, 2.0, 1e-9);
	EXPECT_NEAR(ev[0].gap, 1.0, 1e-9);
	EXPECT_EQ(ev[1].kind, TWallEventKind::End);
	EXPECT_NEAR(ev[1].along, 5.0, 1e-9);
	EXPECT_EQ(ev[0].side, +1);
	EXPECT_EQ(ev[1].side, +1);
}

TEST(events, collinearSegmentsFollowTheModel)
{
	TScene sc;
	sc.wall(1, 0.3, 3.0).wall(1.1, 4.0, 6.0).wall(1.3, 6.5, 8.0);
	const auto idx = gvgmap::laser::collinearWallSegments(
	    sc.segs, sc.corridor, +1, 0.15, mrpt::DEG2RAD(10.0));
	ASSERT_EQ(idx.size(), 2u);
	EXPECT_EQ(idx[0], 0u);
	EXPECT_EQ(idx[1], 1u);
	// The segment selected as wall1 is always included.
	sc.corridor.wall1 = 2;
	EXPECT_EQ(
	    gvgmap::laser::collinearWallSegments(
	        sc.segs, sc.corridor, +1, 0.15, mrpt::DEG2RAD(10.0))
	        .size(),
	    3u);
}

TEST(events, invalidCorridorGivesNothing)
{
	TScene sc;
	sc.wall(1, 0.3, 3.0).wall(1, 4.5, 10.0);
	sc.corridor.valid = false;
	EXPECT_TRUE(
	    detectWallEvents(sc.segs, sc.corridor, TEventOptions()).empty());
}

TEST(events, optionsRoundTripAndValidation)
{
	TEventOptions o;
	o.angle_tol = mrpt::DEG2RAD(7.0);
	o.discontinuity_min_gap_m = 0.9;
	o.infer_end_from_see_through = false;
	mrpt::config::CConfigFileMemory saved;
	o.saveToConfigFile(saved, "events");
	// Through the ini text, as a user would read it.
	std::string txt;
	saved.getContent(txt);
	mrpt::config::CConfigFileMemory cfg(txt);
	EXPECT_NEAR(cfg.read_double("events", "angle_tol_deg", 0), 7.0, 1e-9);
	TEventOptions o2;
	o2.loadFromConfigFile(cfg, "events");
	EXPECT_NEAR(o2.angle_tol, mrpt::DEG2RAD(7.0), 1e-12);
	EXPECT_DOUBLE_EQ(o2.discontinuity_min_gap_m, 0.9);
	EXPECT_FALSE(o2.infer_end_from_see_through);
	EXPECT_DOUBLE_EQ(o2.lookahead_m, 6.0);
	cfg.write("events", "lookahead_m", 0.0);
	EXPECT_ANY_THROW(o2.loadFromConfigFile(cfg, "events"));
}
