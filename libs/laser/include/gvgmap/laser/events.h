/* gvgmap: events along the tracked corridor walls (Hayet et al. IROS 2002,
 * section 2: "two segments belonging to the same wall on the corridor are
 * disconnected by a length superior to a given threshold (discontinuity)
 * and [...] the end of a wall (end)"; main loop line "check for events").
 *
 * Algorithm, for each tracked wall (side +1 = wall1 = left, -1 = wall2 =
 * right), in the corridor frame of TCorridorFrame (s along, t lateral):
 *  1. Collect the segments collinear with the wall line t = side*w/2 of the
 *     corridor model: both end points within line_dist_tol of the line and
 *     direction within angle_tol of the corridor direction (the segment
 *     selected as the wall in this scan, corridor.wall1/wall2, is always
 *     included). Segments shorter than min_segment_length_m are ignored.
 *  2. Sort their along intervals [s_near, s_far] and sweep them from the
 *     robot forwards, keeping the reach (farthest s so far). Intervals that
 *     start beyond lookahead_m are ignored.
 *  3. A gap between the reach and the next interval longer than
 *     discontinuity_min_gap_m is a Discontinuity: position = the point where
 *     the wall stops, resume = where it resumes, gap = along distance between
 *     them, along = s of position. Gaps entirely behind the robot (resume
 *     at s <= 0) are not reported.
 *  4. The far end of the farthest segment is an End when 0 < s <=
 *     lookahead_m and its end point is Real or Occluded. An Open end point
 *     (field of view / max range limit) is not an End, unless
 *     infer_end_from_see_through is set and another segment has an end
 *     point at the same bearing (within see_through_bearing_tol) at least
 *     see_through_min_jump_m farther: the laser saw past the wall, so the
 *     wall really ends there (a convex corner seen with a range jump).
 * Events are returned sorted by side (left first), then along.
 */
#pragma once

#include <gvgmap/laser/CWallTracker.h>
#include <gvgmap/laser/types.h>
#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/core/bits_math.h>

#include <cstddef>
#include <vector>

namespace gvgmap::laser
{
struct TEventOptions : public mrpt::config::CLoadableOptions
{
	void loadFromConfigFile(
	    const mrpt::config::CConfigFileBase& c, const std::string& s) override;
	void saveToConfigFile(
	    mrpt::config::CConfigFileBase& c, const std::string& s) const override;

	/** Max distance of a segment's end points to the wall line [m] (default
	 * 0.15) */
	double line_dist_tol = 0.15;
	/** Max angle between a segment and the corridor direction [rad] (ini
	 * key angle_tol_deg, default 10 deg) */
	double angle_tol = mrpt::DEG2RAD(10.0);
	/** Events are looked for up to this distance ahead [m] (default 6.0) */
	double lookahead_m = 6.0;
	/** Minimum gap between two collinear segments for a discontinuity [m]
	 * (default 0.7) */
	double discontinuity_min_gap_m = 0.7;
	/** Collinear segments shorter than this are ignored [m] (default
	 * 0.05) */
	double min_segment_length_m = 0.05;
	/** Treat an Open far end as an End when the laser saw past it [bool]
	 * (default true) */
	bool infer_end_from_see_through = true;
	/** Bearing tolerance of the see-through test [rad] (ini key
	 * see_through_bearing_tol_deg, default 1.5 deg) */
	double see_through_bearing_tol = mrpt::DEG2RAD(1.5);
	/** Minimum range jump of the see-through test [m] (default 0.5) */
	double see_through_min_jump_m = 0.5;
};

/** Indices of the segments collinear with the tracked wall of `side` (+1
 * left, -1 right), by increasing along distance of their near end. */
std::vector<size_t> collinearWallSegments(
    const std::vector<TLineSegment>& segs, const TCorridorEstimate& corridor,
    int side, double lineDistTol, double angleTol,
    double minSegmentLength = 0.0);

/** Discontinuity and End events on both tracked walls (see the file header).
 * Returns nothing when the corridor estimate is not valid. */
std::vector<TWallEvent> detectWallEvents(
    const std::vector<TLineSegment>& segs, const TCorridorEstimate& corridor,
    const TEventOptions& opt);

}  // namespace gvgmap::laser
