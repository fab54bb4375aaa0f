#include <gtest/gtest.h>
#include <gvgmap/gvg/geometry.h>

using gvgmap::gvg::TVoronoiCurve;
using mrpt::math::TPoint2D;

TEST(geometry, parabolaIsEquidistantToFocusAndDirectrix)
{
	TVoronoiCurve c;
	c.v0 = {-1, 1};  // on the parabola of focus (0, 1), directrix y = 0
	c.v1 = {2, 2.5};
	c.setParabola({0, 1}, {-5, 0}, {5, 0});
	ASSERT_TRUE(c.parabola);
	for (double s : {0.0, 0.3, 0.7, 1.0})
	{
		const TPoint2D p = c.at(s);
		EXPECT_NEAR((p - TPoint2D(0, 1)).norm(), p.y, 1e-9) << s;
	}
	EXPECT_NEAR(c.at(0).x, -1, 1e-9);
	EXPECT_NEAR(c.at(1).x, 2, 1e-9);
	// Arc length of y = (x^2 + 1) / 2 from x = -1 to 2:
	// [x sqrt(1 + x^2) + asinh(x)] / 2 = 2.9579 + 1.1478.
	EXPECT_NEAR(c.approxLength(), 4.1057, 0.01);
}

TEST(geometry, straightEdgeClippedToTheSightDisc)
{
	TVoronoiCurve c;
	c.v0 = {-100, 1};
	c.v1 = {100, 1};
	double s0, s1;
	ASSERT_TRUE(c.clipToDisc({0, 0}, 2, s0, s1));
	// |x| <= sqrt(4 - 1) on y = 1
	EXPECT_NEAR(c.at(s0).x, -std::sqrt(3.0), 1e-9);
	EXPECT_NEAR(c.at(s1).x, std::sqrt(3.0), 1e-9);
	EXPECT_FALSE(c.clipToDisc({0, 5}, 2, s0, s1));
}

TEST(geometry, farParabolaClippedConservatively)
{
	// Focus (0, 0.01) over y = 0, vertices 1 km out: the clipped arc holds
	// every point within 8 m of the origin, and is short.
	TVoronoiCurve c;
	c.v0 = {-1000, (1000.0 * 1000 + 1e-4) / 0.02};
	c.v1 = {1000, (1000.0 * 1000 + 1e-4) / 0.02};
	c.setParabola({0, 0.01}, {-1, 0}, {1, 0});
	double s0, s1;
	ASSERT_TRUE(c.clipToDisc({0, 0}, 8, s0, s1));
	// Every point of the curve within the disc is inside [s0, s1].
	int inside = 0;
	for (double x = -1; x <= 1; x += 1e-3)
	{
		const double sx = (x + 1000) / 2000;
		if (c.at(sx).norm() <= 8)
		{
			inside++;
			EXPECT_GE(sx, s0 - 1e-12) << x;
			EXPECT_LE(sx, s1 + 1e-12) << x;
		}
	}
	EXPECT_GT(inside, 700);                   // |x| < 0.3999 (y = 8 there)
	EXPECT_LT(c.approxLength(s0, s1), 20.0);  // vs 1e8 for the whole arc
}
