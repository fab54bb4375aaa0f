/* gvgmap: the free space of a simulated world on a grid: wall raster, the
 * area a disc robot can sweep from a start point, and a default start point.
 * Used by the ground-truth GVG (which part of the exact Voronoi diagram the
 * robot can live on) and by the simulator to place the robot. */
#pragma once

#include <gvgmap/sim/TWorld.h>
#include <mrpt/math/TPoint2D.h>

#include <opencv2/core.hpp>

namespace gvgmap::sim
{
/** The walls of a world on a square grid. Cell (col, row) covers
 * [origin.x + col*res, origin.x + (col+1)*res) x [origin.y + row*res, ...):
 * row 0 is the lowest y (not the image convention). */
struct TWorldRaster
{
	/** 255 where a wall passes through the cell, 0 elsewhere. */
	cv::Mat1b occupied;
	double resolution = 0.05;  //!< [m] cell side
	/** World coordinates of the corner of cell (0,0) (its lowest x and y). */
	mrpt::math::TPoint2D origin{0, 0};

	int cols() const { return occupied.cols; }
	int rows() const { return occupied.rows; }
	bool contains(int col, int row) const
	{
		return col >= 0 && row >= 0 && col < cols() && row < rows();
	}
	/** The cell containing p, as (x = col, y = row); may be outside. */
	cv::Point cellOf(const mrpt::math::TPoint2D& p) const;
	mrpt::math::TPoint2D cellCentre(int col, int row) const
	{
		return {
		    origin.x + (col + 0.5) * resolution,
		    origin.y + (row + 0.5) * resolution};
	}
	/** Value of a same-sized mask at the cell of p; false outside. */
	bool maskAt(const cv::Mat1b& mask, const mrpt::math::TPoint2D& p) const;
};

/** Rasterizes the walls over their bounding box grown by `margin` [m]: each
 * wall marks every cell its segment passes through (a 4-connected
 * supercover), so walls meeting at a point or touching another wall are
 * watertight even for an 8-connected flood fill.
 * \exception std::invalid_argument if resolution <= 0, margin < 0, or the
 * grid would exceed 10^8 cells. */
TWorldRaster rasterizeWorld(
    const TWorld& world, double resolution = 0.05, double margin = 1.0);

/** Cells a disc robot of `robot_radius` [m] can cover when its centre moves
 * from `seed` without touching walls: the centres are the free cells with a
 * distance transform >= robot_radius, flood-filled (8-connected) from the
 * seed's cell, or from the nearest such cell when the seed's own is not one
 * (nearest within the seed's free region when the seed is in a free cell,
 * so never across a wall); the result is that set dilated by robot_radius,
 * within free cells (255 = reachable, same size as raster.occupied). All zero
 * when no cell is far enough from the walls. `centres`, if given, receives the
 * reachable centre cells before dilation. */
cv::Mat1b reachableFree(
    const TWorldRaster& raster, const mrpt::math::TPoint2D& seed,
    double robot_radius, cv::Mat1b* centres = nullptr);

/** world.free_point when set; otherwise, at 0.05 m, the centre of the free
 * cell with the largest clearance in the largest enclosed free region (free
 * cells not connected to the raster border; the largest by area, so that
 * the inside of a closed obstacle is not chosen over the corridors around
 * it); of equal clearances, the one nearest to the middle of the raster.
 * A world with no enclosed region (not supported by the ground truth, which
 * expects closed worlds): the same inside the walls' bounding box.
 * \exception std::runtime_error if the world has no walls. */
mrpt::math::TPoint2D defaultFreePoint(const TWorld& world);

}  // namespace gvgmap::sim
