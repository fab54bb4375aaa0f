/* gvgmap: the local GVG of one scan, from the segmented laser data.
 * A confirmed meet-point is "the point equidistant to at least three
 * obstacles" (paper, section 2). We compute it exactly, as a vertex of the
 * Voronoi diagram of the scan's line segments and isolated returns
 * (Boost.Polygon's segment Voronoi, integer millimetres), then:
 *  1. keep primary Voronoi edges whose both ends have clearance >=
 *     min_clearance and lie in the free space seen by the scan (inside the
 *     scan polygon); an edge leaving the seen region is cut there and becomes
 *     an "open" branch: a path leading out of sight (an exit);
 *  2. prune spurs, repeatedly: closed leaf branches shorter than
 *     spur_length, or whose clearance falls fast (branches into concave
 *     corners, door frames, clutter); a dead-end corridor keeps its branch;
 *  3. vertices of degree >= 3 are meet-points; those joined by a branch
 *     shorter than merge_distance are one meet-point (a crossing is two
 *     degree-3 vertices unless perfectly symmetric);
 *  4. each meet-point gets the bearings of its branches (its exits), and
 *     closed leaves with a large clearance are dead ends.
 * Costs 77-149 us for a real 361-beam scan with max_range 8 m (44-131 us
 * with gvgmap-build's 6 m; 20-40 sites), most of it in
 * Boost's construction: its floating-point error bound is too loose for
 * every point-segment-segment circle event of real scans; those are
 * refined in long double first (src/refinedCircles.h), and only the few
 * left take its big-integer path. See README, Performance. */
#pragma once

#include <gvgmap/laser/segmentation.h>
#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/math/TPoint2D.h>

#include <array>
#include <vector>

namespace gvgmap::gvg
{
struct TLocalGvgOptions : public mrpt::config::CLoadableOptions
{
	/** [m] free space narrower than 2x this is not part of the GVG: the
	 * robot cannot go there (default 0.35) */
	double min_clearance = 0.45;
	/** [m] closed leaf branches shorter than this are pruned (0.6) */
	double spur_length = 0.6;
	/** closed leaf branches shorter than this times the clearance they lose
	 * (junction - leaf) run into a corner: pruned (2.5) */
	double spur_clearance_ratio = 2.5;
	/** [m] meet-points joined by a shorter branch are merged (0.8) */
	double merge_distance = 0.8;
	/** [m] isolated returns closer than this to the previous kept one are
	 * dropped from the Voronoi input (0.1) */
	double point_spacing = 0.1;
	/** [m] obstacles farther than this are ignored (8.0) */
	double max_range = 8.0;
	/** [m] a point is "seen free" when nearer than the scan's range in its
	 * direction minus this margin (0.1) */
	double visibility_margin = 0.1;
	/** [m] branch length over which the exit bearing is measured (1.0) */
	double exit_direction_length = 1.0;
	/** [m] a closed leaf with at least this clearance is a dead end (0.6) */
	double dead_end_clearance = 0.6;

	void loadFromConfigFile(
	    const mrpt::config::CConfigFileBase& c,
	    const std::string& section) override;
	void saveToConfigFile(
	    mrpt::config::CConfigFileBase& c,
	    const std::string& section) const override;
};

/** A meet-point (or a dead end, degree 1) seen in one scan, robot frame. */
struct TLocalMeetPoint
{
	mrpt::math::TPoint2D position;
	double clearance = 0;  //!< distance to the nearest obstacles [m]
	std::vector<double> exitBearings;  //!< branch directions [rad]
	std::vector<bool> exitOpen;        //!< branch leads out of sight
	/** The Voronoi vertices merged into it (step 3), those within 0.3 m
	 * of each other as one, at their mean: one for a T junction or a
	 * crossing; two 0.4-0.8 m apart are the T junctions of two doors
	 * offset across a corridor. Degree >= 3 only. */
	std::vector<mrpt::math::TPoint2D> vertices;
	uint32_t degree() const
	{
		return static_cast<uint32_t>(exitBearings.size());
	}
};

struct TLocalGvg
{
	std::vector<TLocalMeetPoint> meetPoints;  //!< degree >= 3
	std::vector<TLocalMeetPoint> deadEnds;    //!< degree 1, closed
	/** Kept GVG branches as straight pieces (for display). */
	std::vector<std::pair<mrpt::math::TPoint2D, mrpt::math::TPoint2D>> edges;
	size_t numSites = 0;  //!< Voronoi input sites
};

/** Of two junctions `a`, `b` merged into a meet-point at `centre`, the one
 * its exit at `bearing` belongs to: the nearer to where the exit crosses a
 * circle of `radius` around the centre (0: a, 1: b). `fromIt` receives the
 * exit's bearing from that junction. */
int exitJunction(
    const mrpt::math::TPoint2D& centre, double bearing, double radius,
    const mrpt::math::TPoint2D& a, const mrpt::math::TPoint2D& b,
    double& fromIt);

/** Whether mp was merged from two vertices at least minSeparation apart
 * (the T junctions of doors offset across a corridor); false when
 * minSeparation <= 0. */
bool isOffsetPair(const TLocalMeetPoint& mp, double minSeparation);

/** An offset pair (isOffsetPair()) as two meet-points, each at its vertex,
 * with the exits nearer to it (exitJunction(), 1 m circle) and the way to
 * the other. */
std::array<TLocalMeetPoint, 2> splitOffsetPair(const TLocalMeetPoint& mp);

TLocalGvg computeLocalGvg(
    const laser::TFilteredScan& scan, const laser::TSegmentation& seg,
    const TLocalGvgOptions& opts);

}  // namespace gvgmap::gvg
