#include <gtest/gtest.h>
#include <gvgmap/gvg/gridVoronoi.h>
#include <mrpt/config/CConfigFileMemory.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <iostream>

using gvgmap::gvg::computeGridSkeleton;
using gvgmap::gvg::computeLocalGridSkeleton;
using gvgmap::gvg::gridCellCentre;
using gvgmap::gvg::TGridJunction;
using gvgmap::gvg::TGridSkeleton;
using gvgmap::gvg::TGridSkeletonOptions;
using mrpt::math::TPoint2D;

namespace
{
constexpr double kRes = 0.05;

/** An all-obstacle mask of w x h metres, origin (0, 0). */
cv::Mat1b blankMask(double w, double h)
{
	return cv::Mat1b(
	    static_cast<int>(std::lround(h / kRes)),
	    static_cast<int>(std::lround(w / kRes)), uint8_t(0));
}

/** Sets the pixels whose centre lies in the open rectangle. */
void carve(
    cv::Mat1b& m, double x0, double y0, double x1, double y1,
    uint8_t value = 255)
{
	for (int r = 0; r < m.rows; r++)
		for (int c = 0; c < m.cols; c++)
		{
			const TPoint2D p = gridCellCentre(c, r, m.rows, kRes, {0, 0});
			if (p.x > x0 && p.x < x1 && p.y > y0 && p.y < y1)
				m(r, c) = value;
		}
}

TGridSkeleton skeletonOf(const cv::Mat1b& m, const TGridSkeletonOptions& o = {})
{
	TGridSkeleton s = computeGridSkeleton(m, kRes, {0, 0}, o);
	for (const auto& j : s.junctions)
		std::cout << "  junction (" << j.pos.x << ", " << j.pos.y << ") degree "
		          << j.degree << " clearance " << j.clearance_m << "\n";
	return s;
}

int countSkeleton(const TGridSkeleton& s)
{
	return cv::countNonZero(s.skeleton);
}

struct TSegment
{
	TPoint2D a, b;
};

/** Ranges to the nearest wall of n beams from `from`, as points. Beams
 * without a hit within 30 m are dropped. */
std::vector<TPoint2D> simulateScan(
    const std::vector<TSegment>& walls, const TPoint2D& from, double first,
    double span, int n)
{
	std::vector<TPoint2D> pts;
	for (int i = 0; i < n; i++)
	{
		const double a = first + i * span / n;
		const double dx = std::cos(a), dy = std::sin(a);
		double best = 30;
		for (const auto& w : walls)
		{
			// from + t d = w.a + u (w.b - w.a)
			const double ex = w.b.x - w.a.x, ey = w.b.y - w.a.y;
			const double den = dx * ey - dy * ex;
			if (std::abs(den) < 1e-12)
				continue;
			const double fx = w.a.x - from.x, fy = w.a.y - from.y;
			const double t = (fx * ey - fy * ex) / den;
			const double u = (fx * dy - fy * dx) / den;
			if (t > 0 && u >= 0 && u <= 1)
				best = std::min(best, t);
		}
		if (best < 30)
			pts.emplace_back(from.x + best * dx, from.y + best * dy);
	}
	return pts;
}

/** Distance [m] from junction j to (x, y). */
double distanceTo(const TGridJunction& j, double x, double y)
{
	return std::hypot(j.pos.x - x, j.pos.y - y);
}
}  // namespace

TEST(gridVoronoi, frameOfPixels)
{
	// 20 rows x 30 cols at 0.1 m, origin (-1, 2): a free block on rows
	// 4..8 and cols 5..25 has its centre line on row 6.
	cv::Mat1b m(20, 30, uint8_t(0));
	m(cv::Rect(5, 4, 21, 5)) = 255;
	const TPoint2D origin(-1.0, 2.0);
	const TPoint2D p = gridCellCentre(5, 4, 20, 0.1, origin);
	EXPECT_NEAR(p.x, -1.0 + 0.55, 1e-12);
	EXPECT_NEAR(p.y, 2.0 + (20 - 1 - 4 + 0.5) * 0.1, 1e-12);
	int c = -1, r = -1;
	ASSERT_TRUE(
	    gvgmap::gvg::gridCellOf({0.03, 3.36}, 20, 30, 0.1, origin, c, r));
	EXPECT_EQ(c, 10);
	EXPECT_EQ(r, 6);
	EXPECT_FALSE(
	    gvgmap::gvg::gridCellOf({-1.01, 3.0}, 20, 30, 0.1, origin, c, r));

	TGridSkeletonOptions o;
	o.spur_length_m = 0.5;
	const TGridSkeleton s = computeGridSkeleton(m, 0.1, origin, o);
	// Clearance = distance between pixel centres: rows 3 and 9 are walls.
	EXPECT_FLOAT_EQ(s.distance_m(6, 15), 0.3f);
	EXPECT_FLOAT_EQ(s.distance_m(4, 15), 0.1f);
	EXPECT_FLOAT_EQ(s.distance_m(0, 0), 0.0f);
	ASSERT_GT(countSkeleton(s), 10);
	for (int rr = 0; rr < m.rows; rr++)
		for (int cc = 0; cc < m.cols; cc++)
			if (s.skeleton(rr, cc))
				EXPECT_EQ(rr, 6) << "col " << cc;
	EXPECT_TRUE(s.junctions.empty());
	ASSERT_EQ(s.endpoints.size(), 2u);
	for (const auto& e : s.endpoints)
	{
		EXPECT_NEAR(e.pos.y, 3.35, 1e-9);
		EXPECT_GT(e.pos.x, -0.5);
		EXPECT_LT(e.pos.x, 1.6);
		EXPECT_NEAR(e.clearance_m, 0.3, 1e-6);
	}
}

TEST(gridVoronoi, straightCorridorHasNoJunction)
{
	cv::Mat1b m = blankMask(12, 4);
	carve(m, 1, 1, 11, 3);  // 10 m x 2 m, closed ends
	const TGridSkeleton s = skeletonOf(m);
	EXPECT_EQ(s.junctions.size(), 0u);
	ASSERT_EQ(s.endpoints.size(), 2u);
	for (const auto& e : s.endpoints)
		EXPECT_NEAR(e.pos.y, 2.0, 0.06);
	// A centred line at least 7 m long.
	EXPECT_GT(countSkeleton(s), static_cast<int>(7.0 / kRes));
	for (int r = 0; r < m.rows; r++)
		for (int c = 0; c < m.cols; c++)
			if (s.skeleton(r, c))
				EXPECT_NEAR(
				    gridCellCentre(c, r, m.rows, kRes, {0, 0}).y, 2.0, 0.06);
}

TEST(gridVoronoi, teeHasOneDegree3Junction)
{
	cv::Mat1b m = blankMask(14, 8);
	carve(m, 1, 5, 13, 7);   // main corridor, centre line y = 6
	carve(m, 6, 1, 8, 5.5);  // stem going down, centre line x = 7
	const TGridSkeleton s = skeletonOf(m);
	ASSERT_EQ(s.junctions.size(), 1u);
	const TGridJunction& j = s.junctions[0];
	EXPECT_EQ(j.degree, 3);
	// Voronoi vertex: equidistant to the top wall and both stem corners.
	EXPECT_LT(distanceTo(j, 7.0, 5.75), 0.3);
	EXPECT_NEAR(j.clearance_m, 1.2, 0.15);
	EXPECT_EQ(s.endpoints.size(), 3u);
}

TEST(gridVoronoi, crossingHasOneDegree4Junction)
{
	cv::Mat1b m = blankMask(14, 12);
	carve(m, 1, 5, 13, 7);
	carve(m, 6, 0.5, 8, 11.5);
	const TGridSkeleton s = skeletonOf(m);
	ASSERT_EQ(s.junctions.size(), 1u);
	EXPECT_EQ(s.junctions[0].degree, 4);
	EXPECT_LT(distanceTo(s.junctions[0], 7.0, 6.0), 0.3);
	EXPECT_EQ(s.endpoints.size(), 4u);
}

TEST(gridVoronoi, diagonalCrossingHasOneDegree4Junction)
{
	// Two corridors 1.2 m wide along the diagonals of a 12 x 12 m square,
	// crossing at (6, 6): the thinned skeleton keeps a 2x2 block there, no
	// pixel of which has three transitions (CARMEN Intel has one, at (5.7,
	// 0.9), which the reference missed until blocks were junctions too).
	cv::Mat1b m = blankMask(12, 12);
	for (int r = 0; r < m.rows; r++)
		for (int c = 0; c < m.cols; c++)
		{
			const TPoint2D p = gridCellCentre(c, r, m.rows, kRes, {0, 0});
			const double d1 = std::abs(p.y - p.x) / std::sqrt(2.0);
			const double d2 = std::abs(p.y + p.x - 12) / std::sqrt(2.0);
			if ((d1 < 0.6 || d2 < 0.6) && p.x > 1 && p.x < 11 && p.y > 1 &&
			    p.y < 11)
				m(r, c) = 255;
		}
	const TGridSkeleton s = skeletonOf(m);
	ASSERT_EQ(s.junctions.size(), 1u);
	EXPECT_EQ(s.junctions[0].degree, 4);
	EXPECT_LT(distanceTo(s.junctions[0], 6.0, 6.0), 0.2);
}

TEST(gridVoronoi, elbowHasNoJunction)
{
	cv::Mat1b m = blankMask(10, 10);
	carve(m, 1, 1, 9, 3);
	carve(m, 7, 1, 9, 9);
	const TGridSkeleton s = skeletonOf(m);
	EXPECT_EQ(s.junctions.size(), 0u);
	EXPECT_EQ(s.endpoints.size(), 2u);
}

TEST(gridVoronoi, roomThroughDoorGivesJunctionAtTheDoor)
{
	cv::Mat1b m = blankMask(14, 7);
	carve(m, 1, 1, 13, 3);         // corridor, centre line y = 2
	carve(m, 5.5, 3.2, 8.5, 6.2);  // 3 m x 3 m room behind a 0.2 m wall
	carve(m, 6.5, 2.9, 7.5, 3.3);  // 1 m door centred on x = 7
	const TGridSkeleton s = skeletonOf(m);
	ASSERT_EQ(s.junctions.size(), 1u);
	EXPECT_EQ(s.junctions[0].degree, 3);
	// Voronoi vertex: equidistant to the far wall (y = 1) and the jambs.
	EXPECT_LT(distanceTo(s.junctions[0], 7.0, 2.06), 0.3);
	// The branch into the room is kept (its leaf clearance is ~1.5 m).
	bool leafInRoom = false;
	for (const auto& e : s.endpoints)
		if (e.pos.y > 3.5 && e.clearance_m > 1.0)
			leafInRoom = true;
	EXPECT_TRUE(leafInRoom);
}

TEST(gridVoronoi, alcoveSpurIsPruned)
{
	cv::Mat1b m = blankMask(14, 8);
	carve(m, 1, 5, 13, 7);
	carve(m, 6, 1, 8, 5.5);
	carve(m, 3, 6.5, 3.6, 7.3);  // 0.3 m deep, 0.6 m wide alcove
	carve(m, 10, 4.7, 11, 5.5);  // 0.3 m deep, 1 m wide, opposite wall
	const TGridSkeleton s = skeletonOf(m);
	ASSERT_EQ(s.junctions.size(), 1u);
	EXPECT_EQ(s.junctions[0].degree, 3);
	EXPECT_LT(distanceTo(s.junctions[0], 7.0, 5.75), 0.3);
}

TEST(gridVoronoi, withoutPruningTheAlcoveMakesJunctions)
{
	cv::Mat1b m = blankMask(14, 8);
	carve(m, 1, 5, 13, 7);
	carve(m, 6, 1, 8, 5.5);
	carve(m, 10, 4.4, 11.2, 5.5);  // 0.6 m deep, 1.2 m wide niche
	TGridSkeletonOptions o;
	o.spur_length_m = 0;
	const TGridSkeleton raw = skeletonOf(m, o);
	EXPECT_GE(raw.junctions.size(), 2u);
	const TGridSkeleton pruned = skeletonOf(m);
	EXPECT_EQ(pruned.junctions.size(), 1u);
}

TEST(gridVoronoi, refinedJunctionsReachTheVoronoiVertex)
{
	TGridSkeletonOptions o;
	o.junction_refine_radius_m = 0.3;
	// T: vertex (7, 5.75), clearance 1.25 (thinning: on y = 6).
	cv::Mat1b tee = blankMask(14, 8);
	carve(tee, 1, 5, 13, 7);
	carve(tee, 6, 1, 8, 5.5);
	TGridSkeleton s = skeletonOf(tee, o);
	ASSERT_EQ(s.junctions.size(), 1u);
	EXPECT_LT(distanceTo(s.junctions[0], 7, 5.75), 0.08);
	EXPECT_NEAR(s.junctions[0].clearance_m, 1.25, 0.05);
	EXPECT_EQ(s.junctions[0].degree, 3);
	// Door: vertex (7, 2.0625), clearance 1.0625.
	cv::Mat1b door = blankMask(14, 7);
	carve(door, 1, 1, 13, 3);
	carve(door, 5.5, 3.2, 8.5, 6.2);
	carve(door, 6.5, 2.9, 7.5, 3.3);
	s = skeletonOf(door, o);
	ASSERT_EQ(s.junctions.size(), 1u);
	EXPECT_LT(distanceTo(s.junctions[0], 7, 2.0625), 0.08);
	EXPECT_NEAR(s.junctions[0].clearance_m, 1.06, 0.05);
	// +: vertex (7, 6), clearance sqrt(2).
	cv::Mat1b cross = blankMask(14, 12);
	carve(cross, 1, 5, 13, 7);
	carve(cross, 6, 0.5, 8, 11.5);
	s = skeletonOf(cross, o);
	ASSERT_EQ(s.junctions.size(), 1u);
	EXPECT_LT(distanceTo(s.junctions[0], 7, 6), 0.08);
	EXPECT_NEAR(s.junctions[0].clearance_m, M_SQRT2, 0.05);
}

TEST(gridVoronoi, thinningOfARing)
{
	// A 1 px ring survives, a filled disc collapses to (almost) a point.
	cv::Mat1b ring(40, 40, uint8_t(0));
	cv::circle(ring, {20, 20}, 12, cv::Scalar(255), 3);
	const cv::Mat1b t = gvgmap::gvg::thinBinaryMask(ring);
	EXPECT_GT(cv::countNonZero(t), 50);
	cv::Mat1b bg = 255 - t;
	cv::Mat1i labels;
	EXPECT_EQ(cv::connectedComponents(bg, labels, 4), 3);  // outside + hole
	cv::Mat1b disc(40, 40, uint8_t(0));
	cv::circle(disc, {20, 20}, 10, cv::Scalar(255), -1);
	EXPECT_LE(cv::countNonZero(gvgmap::gvg::thinBinaryMask(disc)), 4);
}

TEST(gridVoronoi, localGridInACrossing)
{
	// Robot at the centre of a + crossing of 2 m wide corridors with 30 m
	// long arms, 360 deg scan.
	std::vector<TSegment> walls;
	for (double s : {-1.0, 1.0})
	{
		walls.push_back({{-30, s}, {-1, s}});
		walls.push_back({{1, s}, {30, s}});
		walls.push_back({{s, -30}, {s, -1}});
		walls.push_back({{s, 1}, {s, 30}});
	}
	const TGridSkeleton s = computeLocalGridSkeleton(
	    simulateScan(walls, {0, 0}, -M_PI, 2 * M_PI, 720));
	EXPECT_EQ(s.skeleton.rows, 200);
	EXPECT_EQ(s.skeleton.cols, 200);
	EXPECT_NEAR(s.origin.x, -5.0, 1e-12);
	EXPECT_NEAR(s.origin.y, -5.0, 1e-12);
	ASSERT_EQ(s.junctions.size(), 1u);
	EXPECT_EQ(s.junctions[0].degree, 4);
	EXPECT_LT(std::hypot(s.junctions[0].pos.x, s.junctions[0].pos.y), 0.3);
	std::cout << "local 200x200: raster " << s.timing.rasterise * 1e3
	          << " ms, distance " << s.timing.distance * 1e3 << " ms, thinning "
	          << s.timing.thinning * 1e3 << " ms, pruning "
	          << s.timing.pruning * 1e3 << " ms, junctions "
	          << s.timing.junctions * 1e3 << " ms\n";
}

TEST(gridVoronoi, localGridInATee)
{
	// Robot in the stem (x in [-1, 1]) 0.5 m before the main corridor
	// (y in [0.5, 2.5]). Voronoi vertex at (0, 1.25).
	const std::vector<TSegment> walls = {
	    {{-30, 2.5}, {30, 2.5}},
	    {{-30, 0.5}, {-1, 0.5}},
	    {{1, 0.5}, {30, 0.5}},
	    {{-1, -30}, {-1, 0.5}},
	    {{1, -30}, {1, 0.5}}};
	const auto pts = simulateScan(walls, {0, 0}, -M_PI, 2 * M_PI, 720);
	const TGridSkeleton s = computeLocalGridSkeleton(pts);
	ASSERT_EQ(s.junctions.size(), 1u);
	EXPECT_EQ(s.junctions[0].degree, 3);
	EXPECT_LT(
	    std::hypot(s.junctions[0].pos.x, s.junctions[0].pos.y - 1.25), 0.3);

	// The same scan seen from a robot 1 m to the left and turned by 90 deg
	// (robot frame = grid frame): the junction moves with it.
	std::vector<TPoint2D> turned;
	for (const auto& p : pts)
		turned.emplace_back(-p.y, p.x);
	const TGridSkeleton t = computeLocalGridSkeleton(turned);
	ASSERT_EQ(t.junctions.size(), 1u);
	EXPECT_LT(
	    std::hypot(t.junctions[0].pos.x + 1.25, t.junctions[0].pos.y), 0.3);
}

TEST(gridVoronoi, localGridFrontScanOfAnOpenTee)
{
	// A 180 deg scanner in the stem sees both arms of the T but not the
	// stem behind it: the free polygon closes through the sensor.
	const std::vector<TSegment> walls = {
	    {{-30, 2.5}, {30, 2.5}},
	    {{-30, 0.5}, {-1, 0.5}},
	    {{1, 0.5}, {30, 0.5}},
	    {{-1, -30}, {-1, 0.5}},
	    {{1, -30}, {1, 0.5}}};
	const auto pts = simulateScan(walls, {0, 0}, 0, M_PI, 181);
	const TGridSkeleton s = computeLocalGridSkeleton(pts);
	// Nothing behind the sensor is free.
	EXPECT_EQ(cv::countNonZero(s.distance_m(cv::Rect(0, 102, 200, 98))), 0);
	// Both arms end near the grid border; the stem branch is short and
	// survives or not depending on its leaf clearance (~1 m here), so at
	// most the one junction of the T shows up.
	EXPECT_LE(s.junctions.size(), 1u);
	int armLeaves = 0;
	for (const auto& e : s.endpoints)
		armLeaves += std::abs(e.pos.x) > 3.0 && e.pos.y > 0.5 && e.pos.y < 2.5;
	EXPECT_EQ(armLeaves, 2);
}

TEST(gridVoronoi, optionsRoundTrip)
{
	TGridSkeletonOptions o;
	o.min_clearance_m = 0.3;
	o.spur_length_m = 1.5;
	o.junction_merge_m = 0.7;
	o.junction_refine_radius_m = 0.25;
	o.local_grid_cells = 300;
	mrpt::config::CConfigFileMemory cfg;
	o.saveToConfigFile(cfg, "grid");
	// (values written with padding are only read back once re-parsed)
	mrpt::config::CConfigFileMemory parsed(cfg.getContent());
	TGridSkeletonOptions p;
	p.loadFromConfigFile(parsed, "grid");
	EXPECT_DOUBLE_EQ(p.min_clearance_m, 0.3);
	EXPECT_DOUBLE_EQ(p.spur_length_m, 1.5);
	EXPECT_DOUBLE_EQ(p.junction_merge_m, 0.7);
	EXPECT_DOUBLE_EQ(p.junction_refine_radius_m, 0.25);
	EXPECT_EQ(p.local_grid_cells, 300);
	parsed.write("grid", "resolution_m", -1.0);
	EXPECT_ANY_THROW(p.loadFromConfigFile(parsed, "grid"));
}
