#include <gtest/gtest.h>
#include <gvgmap/gvg/trail.h>

using gvgmap::gvg::wayBackOverTrail;
using mrpt::math::TPoint2D;
using mrpt::math::TPose2D;

namespace
{
// Poses every 0.05 m from a to b.
void drive(std::vector<TPose2D>& trail, TPoint2D a, TPoint2D b)
{
	const int n = static_cast<int>((b - a).norm() / 0.05);
	for (int i = 0; i <= n; i++)
		trail.emplace_back(
		    a.x + (b.x - a.x) * i / n, a.y + (b.y - a.y) * i / n, 0);
}

double length(const std::vector<TPoint2D>& way)
{
	double l = 0;
	for (size_t i = 1; i < way.size(); i++)
		l += (way[i] - way[i - 1]).norm();
	return l;
}
}  // namespace

TEST(trail, wayBackFollowsTheTrailAndTakesItsShortcuts)
{
	// A U driven from (0,0) round to (0,3).
	std::vector<TPose2D> trail;
	drive(trail, {0, 0}, {3, 0});
	drive(trail, {3, 0}, {3, 3});
	drive(trail, {3, 3}, {0, 3});
	auto way = wayBackOverTrail(trail, {0.02, 3.03}, {0, 0});
	ASSERT_GE(way.size(), 2u);
	EXPECT_LT((way.front() - TPoint2D(0, 3)).norm(), 0.06);
	EXPECT_LT((way.back() - TPoint2D(0, 0)).norm(), 0.06);
	EXPECT_NEAR(length(way), 9.0, 0.15);
	for (const auto& p : way)  // on the trail: x or y at 0 or 3
		EXPECT_TRUE(
		    std::min(std::abs(p.x), std::abs(p.x - 3)) < 0.03 ||
		    std::min(std::abs(p.y), std::abs(p.y - 3)) < 0.03);

	// Back and forth along the top for a while, then straight down beside
	// the start: the way back takes the short side, once.
	for (int k = 0; k < 20; k++)
	{
		drive(trail, {0, 3}, {1, 3});
		drive(trail, {1, 3}, {0, 3});
	}
	drive(trail, {0, 3}, {0, 0.5});
	way = wayBackOverTrail(trail, {0, 3}, {0, 0});
	// (0,0.5) to (0,0) is no link: round the U still.
	EXPECT_NEAR(length(way), 9.0, 0.15);
	drive(trail, {0, 0.5}, {0, 0.1});
	way = wayBackOverTrail(trail, {0, 3}, {0, 0});
	EXPECT_NEAR(length(way), 3.0, 0.15);
	EXPECT_LT(way.size(), 80u);  // one point per 0.05 m cell at most

	// Nowhere near the trail: no way.
	EXPECT_TRUE(wayBackOverTrail(trail, {1.5, 1.5}, {0, 0}).empty());
	EXPECT_TRUE(wayBackOverTrail(trail, {0, 3}, {1.5, 1.5}).empty());
	EXPECT_TRUE(wayBackOverTrail({}, {0, 3}, {0, 0}).empty());
}
