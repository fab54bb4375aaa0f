/* laser::pairWalls and laser::axisHeading on synthetic walls. */
#include <gtest/gtest.h>
#include <gvgmap/laser/CWallHeading.h>
#include <mrpt/core/bits_math.h>

#include <cmath>

using namespace gvgmap::laser;
using mrpt::poses::CPose2D;

namespace
{
/** A fitted wall from a to b with the given direction variance. */
TLineSegment wall(double ax, double ay, double bx, double by, double var)
{
	TLineSegment s;
	s.p0 = {ax, ay};
	s.p1 = {bx, by};
	s.theta = std::atan2(by - ay, bx - ax) - M_PI / 2;
	s.cov.setZero();
	s.cov(0, 0) = var;
	s.cov(1, 1) = 1e-4;
	return s;
}
}  // namespace

TEST(CWallHeading, pairsTheSameWallsAndMeasuresTheirRotation)
{
	// The map: a corridor along x (walls at y = +-1) and a wall across it.
	const std::vector<TLineSegment> map{
	    wall(0, -1, 10, -1, 1e-8), wall(0, 1, 10, 1, 1e-8),
	    wall(10, -1, 10, 1, 1e-6)};
	// The robot at (2, 0) sees them rotated by -0.5 deg: its heading
	// estimate is 0.5 deg short.
	const double err = mrpt::DEG2RAD(0.5);
	const CPose2D truth(2, 0, 0), guess(2, 0, -err);
	std::vector<TLineSegment> seen;
	for (const auto& m : map)
	{
		double ax, ay, bx, by;
		truth.inverseComposePoint(m.p0.x, m.p0.y, ax, ay);
		truth.inverseComposePoint(m.p1.x, m.p1.y, bx, by);
		seen.push_back(wall(ax, ay, bx, by, m.cov(0, 0)));
	}
	seen.push_back(wall(1, 3, 1, 4, 1e-6));  // a wall the map does not have
	TWallHeadingOptions o;
	std::optional<double> d;
	const auto pairs = pairWalls(map, seen, guess, o, d);
	ASSERT_EQ(pairs.size(), 4u);
	EXPECT_EQ(pairs[0], 0);
	EXPECT_EQ(pairs[1], 1);
	EXPECT_EQ(pairs[2], 2);
	EXPECT_EQ(pairs[3], -1);
	ASSERT_TRUE(d);
	EXPECT_NEAR(*d, err, 1e-6);
	// 3 deg off: more than max_correction_deg, a false pair.
	const CPose2D far(2, 0, -mrpt::DEG2RAD(3.0));
	o.max_angle_deg = 5;
	pairWalls(map, seen, far, o, d);
	EXPECT_FALSE(d);
}

TEST(CWallHeading, axisHeadingPutsWallsOnTheBuildingsAxes)
{
	// Walls at 1 deg and 91 deg from the axis 0 (the robot turned 1 deg
	// more than its heading says), and a diagonal one that is ignored.
	const double a = mrpt::DEG2RAD(1.0);
	const std::vector<TLineSegment> walls{
	    wall(0, -1, 5 * std::cos(a), -1 + 5 * std::sin(a), 1e-8),
	    wall(3, 0, 3 - 3 * std::sin(a), 3 * std::cos(a), 1e-8),
	    wall(0, 0, 3, 3, 1e-8)};
	TWallHeadingOptions o;
	const auto h = axisHeading(walls, CPose2D(0, 0, 0), 0.0, o);
	ASSERT_TRUE(h);
	EXPECT_NEAR(h->first, -a, 1e-9);
	EXPECT_GT(h->second, 0.0);
	// Too few metres of walls along the axes.
	o.min_matched_length = 10;
	EXPECT_FALSE(axisHeading(walls, CPose2D(0, 0, 0), 0.0, o));
}

TEST(CWallHeading, axisVotesFindTheBuildingsAxisPastAngledWalls)
{
	// A room turned 2 deg, seen from a heading of 30 deg: walls along its
	// axes (across the 0 / 90 deg seam: 88 and 178 deg) and angled
	// cupboards at 51-61 deg, longer in the first scan than the walls.
	const double axis = mrpt::DEG2RAD(-2.0), phi = mrpt::DEG2RAD(30.0);
	auto along = [&](double deg, double len, double var)
	{
		const double a = mrpt::DEG2RAD(deg) - phi;
		return wall(0, 0, len * std::cos(a), len * std::sin(a), var);
	};
	TAxisVotes v;
	v.add(
	    {along(51, 4.2, 1e-5), along(61, 3.3, 1e-5), along(88, 2, 1e-5)}, phi);
	// Not enough walls seen yet.
	EXPECT_FALSE(v.axis(20, 0.3));
	for (int i = 0; i < 4; i++)
		v.add({along(178.1, 3, 1e-6), along(87.9, 2, 1e-6)}, phi);
	const auto a = v.axis(20, 0.3);
	ASSERT_TRUE(a);
	EXPECT_NEAR(*a, axis, mrpt::DEG2RAD(0.15));
	// With most of the length elsewhere, no axis.
	EXPECT_FALSE(v.axis(20, 0.9));
}
