#include <gtest/gtest.h>
#include <gvgmap/sim/freeSpace.h>

#include <opencv2/imgproc.hpp>

using namespace gvgmap::sim;
using mrpt::math::TPoint2D;

namespace
{
TWorld polygonWorld(const std::vector<std::vector<TPoint2D>>& polys)
{
	TWorld w;
	for (const auto& pl : polys)
		for (size_t i = 0; i < pl.size(); i++)
		{
			TWallSegment s;
			s.a = pl[i];
			s.b = pl[(i + 1) % pl.size()];
			w.walls.push_back(s);
		}
	w.updateBounds();
	return w;
}

// Free cells reached by a flood fill from the raster corner.
cv::Mat1b outside(const TWorldRaster& r, int connectivity)
{
	cv::Mat1b m = r.occupied.clone();
	cv::floodFill(
	    m, cv::Point(0, 0), cv::Scalar(128), nullptr, 0, 0, connectivity);
	return m == 128;
}
}  // namespace

TEST(freeSpace, cellHelpers)
{
	const auto r = rasterizeWorld(
	    polygonWorld({{{0, 0}, {4, 0}, {4, 2}, {0, 2}}}), 0.1, 1.0);
	EXPECT_NEAR(r.origin.x, -1.0, 1e-12);
	EXPECT_NEAR(r.origin.y, -1.0, 1e-12);
	EXPECT_GE(r.cols(), 60);
	EXPECT_GE(r.rows(), 40);
	const cv::Point c = r.cellOf({0.55, -0.95});
	EXPECT_EQ(c.x, 15);
	EXPECT_EQ(c.y, 0);  // row 0 = lowest y
	EXPECT_NEAR(r.cellCentre(15, 0).x, 0.55, 1e-12);
	EXPECT_NEAR(r.cellCentre(15, 0).y, -0.95, 1e-12);
	EXPECT_TRUE(r.maskAt(r.occupied, {2, 0}));       // on the bottom wall
	EXPECT_FALSE(r.maskAt(r.occupied, {2, 1}));      // inside
	EXPECT_FALSE(r.maskAt(r.occupied, {100, 100}));  // outside the raster
}

// Oblique walls (a diamond and a triangle touching it at a vertex) must not
// leak, even for an 8-connected fill.
TEST(freeSpace, wallsAreWatertight)
{
	const auto w = polygonWorld(
	    {{{0, 0}, {3.03, 1.71}, {0.2, 4.37}, {-2.9, 1.3}},
	     {{3.03, 1.71}, {5.5, 0.3}, {5.2, 3.3}}});
	for (double res : {0.05, 0.037, 0.1})
	{
		const auto r = rasterizeWorld(w, res, 1.0);
		for (int conn : {4, 8})
		{
			const cv::Mat1b out = outside(r, conn);
			EXPECT_FALSE(r.maskAt(out, {0.1, 2.0})) << res << " " << conn;
			EXPECT_FALSE(r.maskAt(out, {4.7, 1.5})) << res << " " << conn;
			EXPECT_TRUE(r.maskAt(out, {-2, 4})) << res << " " << conn;
		}
	}
}

// Corridor with a box leaving 0.3 m gaps: a 0.3 m robot cannot pass.
TEST(freeSpace, reachableStopsAtNarrowGaps)
{
	const auto w = polygonWorld(
	    {{{-8, -1}, {8, -1}, {8, 1}, {-8, 1}},
	     {{-1, -0.7}, {1, -0.7}, {1, 0.7}, {-1, 0.7}}});
	const auto r = rasterizeWorld(w);
	cv::Mat1b centres;
	const cv::Mat1b m = reachableFree(r, {-5, 0}, 0.3, &centres);
	EXPECT_TRUE(r.maskAt(m, {-5, 0}));
	EXPECT_TRUE(r.maskAt(m, {-5, 0.9}));  // swept, not a centre
	EXPECT_FALSE(r.maskAt(centres, {-5, 0.9}));
	EXPECT_TRUE(r.maskAt(centres, {-5, 0.5}));
	EXPECT_FALSE(r.maskAt(m, {5, 0}));     // far side
	EXPECT_FALSE(r.maskAt(m, {0, 0}));     // inside the box
	EXPECT_FALSE(r.maskAt(m, {-5, 1.5}));  // outside
	// A smaller robot gets through.
	EXPECT_TRUE(r.maskAt(reachableFree(r, {-5, 0}, 0.1), {5, 0}));
	// A seed in a wall starts from the nearest centre.
	EXPECT_TRUE(r.maskAt(reachableFree(r, {-5, 1.0}, 0.3), {-5, 0}));
	// A seed too near a wall starts from the nearest centre on its side.
	EXPECT_TRUE(r.maskAt(reachableFree(r, {-5, 0.9}, 0.3), {-5, 0}));
	// Too big a robot: nothing (not even outside the walls).
	EXPECT_EQ(cv::countNonZero(reachableFree(r, {-5, 0}, 1.2)), 0);
}

TEST(freeSpace, defaultFreePointAvoidsObstacleInsides)
{
	// Ring corridor round a 6 x 6 block: the block's inside is enclosed too
	// and has more clearance (3 m), but the ring is the larger region.
	const auto ring = polygonWorld(
	    {{{0, 0}, {10, 0}, {10, 10}, {0, 10}},
	     {{2, 2}, {8, 2}, {8, 8}, {2, 8}}});
	const TPoint2D p = defaultFreePoint(ring);
	EXPECT_FALSE(p.x > 2 && p.x < 8 && p.y > 2 && p.y < 8) << p.asString();
	EXPECT_TRUE(p.x > 0 && p.x < 10 && p.y > 0 && p.y < 10) << p.asString();

	// A closed corridor: on its centre line.
	const auto corridor = polygonWorld({{{0, -1}, {16, -1}, {16, 1}, {0, 1}}});
	const TPoint2D q = defaultFreePoint(corridor);
	EXPECT_NEAR(q.y, 0, 0.05);
	EXPECT_NEAR(q.x, 8, 0.05);  // equal clearances: the middle one

	// Explicit free point wins.
	TWorld w = corridor;
	w.free_point = TPoint2D(3, 0.5);
	EXPECT_DOUBLE_EQ(defaultFreePoint(w).x, 3);

	EXPECT_THROW(defaultFreePoint(TWorld()), std::runtime_error);
}
