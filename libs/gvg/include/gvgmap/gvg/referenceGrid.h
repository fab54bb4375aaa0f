/* gvgmap: evaluation reference occupancy and junctions. A laser log with
 * known (corrected) poses is accumulated into an mrpt::maps::
 * COccupancyGridMap2D (simple rays, Bayesian log-odds update), thresholded
 * into a free mask in the grid frame of gridVoronoi.h (ROS map_server
 * convention), cleaned by a morphological close and open, and then the
 * reference junctions are those of its skeleton (computeGridSkeleton) that
 * lie near the driven path: the meet-points the robot should have met
 * (Hayet et al. IROS 2002, section 2).
 */
#pragma once

#include <gvgmap/gvg/gridVoronoi.h>
#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/math/TPoint2D.h>
#include <mrpt/math/TPose2D.h>

#include <opencv2/core/mat.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace gvgmap::gvg
{
/** One laser scan taken at a known pose. Beam i has the bearing
 * angleFirst + i * aperture / (N - 1) in the frame of robotPose, which is
 * the pose of the sensor itself (as in CARMEN FLASER lines). */
struct TPosedScan
{
	mrpt::math::TPose2D robotPose;  //!< map frame [m, rad]
	std::vector<float> ranges;      //!< [m]
	std::vector<bool> valid;        //!< empty = all valid
	double aperture = M_PI;         //!< first to last beam [rad]
	double angleFirst = -M_PI / 2;  //!< bearing of beam 0 [rad]
	double maxRange = 80;           //!< ranges >= maxRange are "no echo" [m]
};

struct TReferenceGridOptions : public mrpt::config::CLoadableOptions
{
	/** Rays are inserted up to this range; a longer return only marks free
	 * cells up to it [m] (default 20). */
	double max_insert_range_m = 20;
	/** MRPT update certainty of one observation, in (0.5, 1) (default
	 * 0.65, MRPT's default). */
	double update_certainty = 0.65;
	/** A cell is free when its MRPT free probability (getCell) exceeds this
	 * (default 0.6). */
	double free_threshold = 0.6;
	/** A cell is occupied when its free probability is below this; the
	 * closing never turns an occupied cell into free (default 0.4). */
	double occupied_threshold = 0.4;
	/** Radius of the square closing of the free space: fills unknown
	 * pin-holes between rays [cells] (default 1, 0 = none). */
	int close_radius_px = 1;
	/** Radius of the square opening of the free space: removes free
	 * speckle, e.g. rays through glass [cells] (default 1, 0 = none). */
	int open_radius_px = 1;
	/** Margin around the scanned area [m] (default 1). */
	double margin_m = 1.0;

	void loadFromConfigFile(
	    const mrpt::config::CConfigFileBase& c, const std::string& s) override;
	void saveToConfigFile(
	    mrpt::config::CConfigFileBase& c, const std::string& s) const override;
};

/** Free mask (255 = free, 0 = obstacle or unknown) of the scans, with
 * `resolution` [m] cells; originOut receives the grid frame origin. */
cv::Mat1b buildFreeMaskFromScans(
    const std::vector<TPosedScan>& scans, double resolution,
    mrpt::math::TPoint2D& originOut, const TReferenceGridOptions& opts = {});

/** A map picture: pixels brighter than thresholdFree are free (255), the
 * rest is 0. Throws std::runtime_error if it cannot be read. */
cv::Mat1b loadFreeMaskFromPng(const std::string& path, int thresholdFree = 250);

/** The junctions of `sk` within maxDist [m] of the polyline `path` (both in
 * the grid frame), in the order of sk.junctions. */
std::vector<TGridJunction> junctionsNearPath(
    const TGridSkeleton& sk, const std::vector<mrpt::math::TPoint2D>& path,
    double maxDist);

}  // namespace gvgmap::gvg
