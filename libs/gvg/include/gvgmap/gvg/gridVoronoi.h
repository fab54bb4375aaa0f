/* gvgmap: grid-based Voronoi baseline (skeleton of the free space of an
 * occupancy grid). It is both the evaluation reference for the meet-points
 * of Hayet et al. IROS 2002 (section 2: meet-points are points equidistant
 * to at least three obstacles, i.e. the vertices of the GVG) and the
 * performance baseline the segment-based local GVG is compared with.
 *
 * Steps of computeGridSkeleton():
 *  1. Euclidean distance transform of the free space (cv::distanceTransform,
 *     DIST_L2, DIST_MASK_PRECISE); pixels outside the image are obstacles.
 *  2. Thinning of the free space: our own Zhang-Suen (CACM 1984) with a
 *     queue of contour pixels (each pixel is re-examined only when one of
 *     its neighbours changed) and lookup tables, followed by a removal of
 *     8-simple non-end pixels, so that the skeleton is 8-connected and one
 *     pixel thin (staircases and 2x2 blocks are gone). Before that cleanup
 *     the result was checked pixel-identical to OpenCV 4.6's
 *     cv::ximgproc::thinning(THINNING_ZHANGSUEN) on the floor plans of
 *     datasets/maps, which takes ~0.9 s on lab_intel.png against ~13 ms
 *     here (ximgproc is therefore not used).
 *  3. Skeleton pixels whose clearance is below min_clearance_m are removed.
 *  4. Iterative spur pruning: a leaf branch (leaf -> junction pixel) is
 *     removed when its effective length (see TGridSkeletonOptions::
 *     spur_length_m) is below spur_length_m and its leaf clearance is not
 *     above spur_length_m (a wide leaf leads into a room or a dead end).
 *     A junction never loses all of its branches in one pass.
 *  5. Junction pixels have >= 3 skeleton branches (number of 0->1
 *     transitions in the circular 8-neighbourhood). They are merged by
 *     single linkage within junction_merge_m; a merged junction sits at the
 *     centroid of its pixels and its degree is the number of skeleton
 *     branches leaving the cluster (branches between two of its pixels that
 *     stay within junction_merge_m of the cluster are internal).
 *     Optionally (junction_refine_radius_m) it then moves to the nearby
 *     skeleton pixel of largest clearance.
 *
 * Grid frame (ROS map_server convention): pixel (col c, row r) of an image
 * of H rows has its centre at x = origin.x + (c + 0.5) res,
 * y = origin.y + (H - 1 - r + 0.5) res; row 0 is the top (max y).
 */
#pragma once

#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/math/TPoint2D.h>

#include <opencv2/core/mat.hpp>

#include <vector>

namespace gvgmap::gvg
{
/** Parameters of the grid skeleton (all distances in metres). */
struct TGridSkeletonOptions : public mrpt::config::CLoadableOptions
{
	/** Skeleton pixels closer than this to an obstacle are dropped [m]
	 * (default 0.25). */
	double min_clearance_m = 0.25;
	/** Leaf branches shorter than this are pruned, iteratively [m]
	 * (default 1.0). The effective length of a branch is its arc length
	 * minus the clearance it loses from the junction to the leaf when
	 * spur_subtract_clearance_drop is true: a branch heading straight into
	 * a wall corner or a shallow alcove loses clearance as fast as it
	 * grows, a real side corridor does not. Branches whose leaf clearance
	 * exceeds spur_length_m are always kept. */
	double spur_length_m = 1.0;
	/** See spur_length_m (default true). */
	bool spur_subtract_clearance_drop = true;
	/** Junction pixels closer than this are merged into one junction at
	 * their centroid [m] (default 0.6). */
	double junction_merge_m = 0.6;
	/** 0 (default): a junction sits at the centroid of its merged pixels.
	 * > 0: it moves to the skeleton pixel of largest clearance connected
	 * to the cluster within this radius of the centroid [m]. Thinning
	 * places a T junction on the centre line of the through corridor,
	 * while the Voronoi vertex (equidistant to the far wall and both
	 * corners, the clearance maximum there) lies further into the stem:
	 * 0.25 m for two 2 m wide corridors. */
	double junction_refine_radius_m = 0;
	/** Cell size of the local grid of computeLocalGridSkeleton() [m]
	 * (default 0.05). computeGridSkeleton() takes its resolution as an
	 * argument. */
	double resolution_m = 0.05;
	/** Side of the square robot-centred local grid [cells] (default 200). */
	int local_grid_cells = 200;
	/** Radius of the dilation of the scan points in the local grid [cells]
	 * (default 1, i.e. a 3x3 square). */
	int local_obstacle_dilate_px = 1;

	void loadFromConfigFile(
	    const mrpt::config::CConfigFileBase& c, const std::string& s) override;
	void saveToConfigFile(
	    mrpt::config::CConfigFileBase& c, const std::string& s) const override;
};

/** A skeleton node: a junction (meet-point) or a leaf. */
struct TGridJunction
{
	mrpt::math::TPoint2D pos;  //!< grid frame [m]
	double clearance_m = 0;    //!< distance to the nearest obstacle [m]
	int degree = 0;            //!< skeleton branches leaving it (1 for a leaf)
};

/** Wall-clock time of each step of the last skeleton computation [s]. */
struct TGridSkeletonTiming
{
	double rasterise = 0;  //!< computeLocalGridSkeleton() only
	double distance = 0;   //!< distance transform
	double thinning = 0;   //!< thinning + one-pixel cleanup
	double pruning = 0;    //!< clearance filter + spur pruning
	double junctions = 0;  //!< junction detection, merging and degrees
	double total() const
	{
		return rasterise + distance + thinning + pruning + junctions;
	}
};

struct TGridSkeleton
{
	cv::Mat1b skeleton;    //!< 255 on skeleton pixels, 0 elsewhere
	cv::Mat1f distance_m;  //!< clearance of every pixel [m] (0 = obstacle)
	std::vector<TGridJunction> junctions;  //!< degree >= 3 after merging
	std::vector<TGridJunction> endpoints;  //!< skeleton leaves (degree 1)
	double resolution = 0;                 //!< [m/pixel]
	mrpt::math::TPoint2D origin;           //!< see the grid frame above [m]
	TGridSkeletonTiming timing;
};

/** Centre of pixel (col, row) of an image of `rows` rows [m]. */
mrpt::math::TPoint2D gridCellCentre(
    int col, int row, int rows, double resolution,
    const mrpt::math::TPoint2D& origin);

/** Pixel holding the point p, false when outside a rows x cols image. */
bool gridCellOf(
    const mrpt::math::TPoint2D& p, int rows, int cols, double resolution,
    const mrpt::math::TPoint2D& origin, int& col, int& row);

/** Zhang-Suen thinning of a binary mask (non-zero = foreground) followed by
 * the one-pixel cleanup; returns 255 on skeleton pixels. Pixels outside the
 * image are background. */
cv::Mat1b thinBinaryMask(const cv::Mat1b& mask);

/** The skeleton of the free space of `freeMask` (255 = free, 0 = obstacle or
 * unknown) with its junctions and leaves, see the steps above. */
TGridSkeleton computeGridSkeleton(
    const cv::Mat1b& freeMask, double resolution,
    const mrpt::math::TPoint2D& origin, const TGridSkeletonOptions& opts = {});

/** "Local Voronoi" baseline: one scan rasterised into a robot-centred
 * local_grid_cells^2 grid of resolution_m cells (grid frame == robot frame,
 * origin at -side/2, -side/2). Obstacles are the scan points dilated by
 * local_obstacle_dilate_px, free space is the inside of the polygon formed
 * by the points sorted by bearing around `sensor` (plus the sensor itself
 * when the largest bearing gap reaches 90 deg, e.g. a 180 deg scanner);
 * then the same steps as computeGridSkeleton(). */
TGridSkeleton computeLocalGridSkeleton(
    const std::vector<mrpt::math::TPoint2D>& scanPointsRobotFrame,
    const TGridSkeletonOptions& opts = {},
    const mrpt::math::TPoint2D& sensor = {0, 0});

/** Positions of a list of junctions (for junctionMatching). */
std::vector<mrpt::math::TPoint2D> positionsOf(
    const std::vector<TGridJunction>& junctions);

}  // namespace gvgmap::gvg
