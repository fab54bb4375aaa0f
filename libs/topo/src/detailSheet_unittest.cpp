/* The close-ups of gvgmap-eval --details-png. */
#include <gtest/gtest.h>
#include <gvgmap/topo/detailSheet.h>

#include <cmath>

using gvgmap::topo::disagreementTiles;
using gvgmap::topo::renderDetailSheet;
using mrpt::math::TPoint2D;

TEST(detailSheet, oneTilePerMissAndPerFalseJunctionMissesFirst)
{
	const std::vector<TPoint2D> detected = {{0, 0}, {5, 0}, {9, 1}};
	const std::vector<TPoint2D> reference = {{0.2, 0}, {5, 3}, {20, 0}};
	const auto tiles = disagreementTiles(detected, reference, {{0, 0}});
	ASSERT_EQ(tiles.size(), 4u);
	EXPECT_EQ(tiles[0].caption, "missed (5.00, 3.00), map 3.0 m");
	EXPECT_EQ(tiles[1].caption, "missed (20.00, 0.00), map 11.0 m");
	EXPECT_EQ(tiles[2].caption, "false (5.00, 0.00), reference 3.0 m");
	EXPECT_EQ(tiles[3].caption, "false (9.00, 1.00), reference 4.5 m");
	EXPECT_EQ(tiles[3].at, TPoint2D(9, 1));
	EXPECT_EQ(
	    disagreementTiles({}, {{1, 2}}, {})[0].caption, "missed (1.00, 2.00)");
}

TEST(detailSheet, tilesAreCentredOnTheirPoints)
{
	// A map with one node at (2, 1); tiles centred on it and 2 m east.
	gvgmap::topo::TMapRenderData d;
	gvgmap::gvg::TMeetPoint n;
	n.id = 0;
	n.mapPose = {2, 1, 0};
	n.pose = n.mapPose;
	n.clearance = 0.2;
	d.graph.nodes.push_back(n);
	d.scanPoints = {{-3, -3}, {7, 5}};
	gvgmap::topo::TDetailSheetOptions o;
	o.columns = 2;
	const cv::Mat sheet = renderDetailSheet(
	    d, {{{2, 1}, "on it"}, {{4, 1}, "east"}, {{2, 1}, "again"}}, o);
	EXPECT_EQ(sheet.cols, 2 * o.tile_px);
	EXPECT_EQ(sheet.rows, 2 * o.tile_px);
	// The node's disc (not white) is at the first tile's centre and 2 m
	// (92 px) left of the second's.
	const auto isWhite = [&](int x, int y)
	{
		const auto p = sheet.at<cv::Vec3b>(y, x);
		return p[0] > 240 && p[1] > 240 && p[2] > 240;
	};
	const int half = o.tile_px / 2, below = 24 + (o.tile_px - 24) / 2;
	const double pxPerM = (o.tile_px - 24) / (2 * o.half_width_m);
	EXPECT_FALSE(isWhite(half + 4, below)) << "node disc in tile 1";
	EXPECT_FALSE(
	    isWhite(o.tile_px + half - int(std::lround(2 * pxPerM)), below))
	    << "node disc 2 m west of tile 2's centre";
	EXPECT_TRUE(isWhite(o.tile_px + half + 4, below + 30));
	EXPECT_TRUE(isWhite(o.tile_px + half + 40, below + 40));
	EXPECT_EQ(renderDetailSheet(d, {}).cols, o.tile_px);
}
