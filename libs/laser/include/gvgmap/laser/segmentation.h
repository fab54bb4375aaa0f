/* gvgmap: segmentation of a filtered scan into line segments (section 2:
 * "Detected laser segments provide a representation (figure 1)...").
 * 1. break the ordered returns into clusters at range jumps and at runs of
 *    invalid beams;
 * 2. split-and-merge: recursively split a cluster at the point farthest from
 *    the chord, then merge neighbours that fit one line;
 * 3. total-least-squares refit of each segment, with the covariance of its
 *    normal-form parameters (theta, rho) and its residual;
 * 4. end-point reliability: Real (a corner, or the physical edge of a surface
 *    seen in front of farther returns), Occluded (the next beam is much
 *    nearer: the surface goes on behind an occluder), Open (invalid beams,
 *    end of the field of view: nothing is known beyond).
 * Returns that belong to no segment (clutter, legs, small objects) are kept
 * as isolated points: they are obstacles for the local GVG. */
#pragma once

#include <gvgmap/laser/types.h>
#include <mrpt/config/CLoadableOptions.h>

#include <vector>

namespace gvgmap::laser
{
struct TSegmentationOptions : public mrpt::config::CLoadableOptions
{
	/** [m] split when a point is farther than this from the chord (0.04) */
	double split_distance = 0.04;
	/** extra split tolerance proportional to range (range noise) (0.01) */
	double split_distance_per_m = 0.01;
	/** [m] consecutive returns farther apart than this break a cluster
	 * (0.25), or farther than break_angle_factor * range * beam step */
	double break_distance = 0.25;
	double break_angle_factor = 6.0;  //!< see break_distance (6)
	uint32_t min_points = 4;          //!< fewer inliers: not a segment (4)
	double min_length = 0.15;  //!< [m] shorter segments are dropped (0.15)
	/** [m] merge neighbours when the joint fit rmse is below this (0.03) */
	double merge_rmse = 0.03;
	/** [m] an end is Occluded when the next return is this much nearer */
	double occlusion_jump = 0.3;
	/** [m] an end is a Real corner when the next segment starts within */
	double corner_distance = 0.2;
	/** [m] floor for the per-point noise used in the covariance (0.01) */
	double sigma_floor = 0.01;

	void loadFromConfigFile(
	    const mrpt::config::CConfigFileBase& c,
	    const std::string& section) override;
	void saveToConfigFile(
	    mrpt::config::CConfigFileBase& c,
	    const std::string& section) const override;
};

struct TSegmentation
{
	std::vector<TLineSegment> segments;                //!< ordered by bearing
	std::vector<mrpt::math::TPoint2D> isolatedPoints;  //!< not in a segment
};

TSegmentation segmentScan(
    const TFilteredScan& scan, const TSegmentationOptions& opts);

/** Total-least-squares fit of points [first, last] of `pts`. */
TLineSegment fitSegment(
    const std::vector<TScanPoint>& pts, size_t first, size_t last,
    double sigmaFloor);

}  // namespace gvgmap::laser
