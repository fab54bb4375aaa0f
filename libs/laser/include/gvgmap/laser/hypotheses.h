/* gvgmap: meet-point hypotheses from the wall events (Hayet et al. IROS
 * 2002, section 2 and figure 1: "a model of the approaching meetpoints mp can
 * be determined according to the configuration of these events and the
 * nature of the found obstacles before the robot actually gets there,
 * typically at about 5 meters from the meetpoint"; main loop "update mp").
 *
 * Everything is computed in the corridor frame of TCorridorFrame (s along
 * the bisector, t lateral, left wall t = +w/2, right wall t = -w/2) and the
 * predicted meet-points are returned in the robot frame. A meet-point is the
 * GVG node: the point equidistant to (at least) three obstacles. It is
 * computed exactly (Gauss-Newton on the distance differences) from the model
 * of each configuration, the obstacles being wall lines, the front-wall line
 * and corner points (the event positions). Should the solver not converge,
 * the model's initial guess is returned instead.
 *
 * Algorithm:
 *  1. Classify the segments that are not collinear with the tracked walls
 *     (same test as detectWallEvents, wall_line_dist_tol / wall_angle_tol)
 *     and lie ahead, 0 < s <= lookahead_m:
 *     - front wall: within front_wall_angle_tol of the normal of the
 *       corridor, covering at least front_wall_min_overlap * w of the
 *       corridor's lateral span and reaching (or crossing) one wall line
 *       within front_wall_join_tol_m. The nearest one is kept.
 *     - obstacle: any part strictly inside the corridor (|t| <= w/2 -
 *       obstacle_margin_m) and nearer than the front wall. Pieces closer
 *       than obstacle_cluster_dist_m are clustered.
 *     - outside: the rest (walls of branches seen through openings).
 *  2. Events beyond the front wall or at s <= 0 are dropped, and so are
 *     events produced by the occlusion of a wall by an obstacle cluster
 *     (their bearing inside the cluster's bearing span widened by
 *     occlusion_bearing_tol, the cluster being nearer).
 *  3. Hypotheses (s0 = where a wall stops, s1 = where it resumes, f = the
 *     front wall):
 *     - Crossing: a left and a right Discontinuity whose along ranges overlap
 *       by >= crossing_min_overlap of the smaller gap; meet-point
 *       equidistant (least squares) to the four corners.
 *     - TJunctionLeft/Right: every other Discontinuity (branch on its side):
 *       equidistant to the opposite wall line and the two gap corners; for
 *       a gap g on parallel walls of width w this is s = (s0 + s1) / 2,
 *       t = -+ g^2 / (8 w) (towards the branch).
 *     - with a front wall: side k is open when its wall stops at least
 *       min_opening_m before the front wall (End event, or coverage of the
 *       wall). Both open: TJunctionEnd (front line + both corners); left
 *       only: TurnLeft (right wall line + front line + left corner); right
 *       only: TurnRight; none: DeadEnd (the three lines, s = f - w/2).
 *     - without a front wall: both walls End: OpenSpace, at the middle of
 *       the two corners (the crossing towards the open space). One wall
 *       Ends: OpenSpace if, beyond the end, a parallel segment on that side
 *       makes the corridor wider than open_space_width_m (meet-point at the
 *       mouth, on the bisector at the end), else a TJunction on that side,
 *       its branch width given by a far branch wall seen through the
 *       opening, or assumed equal to the corridor width.
 *     - ObstacleAvoidable/Blocking for each obstacle cluster: avoidable when
 *       the larger free gap between the cluster and a wall is >=
 *       robot_width_m + 2 * safety_margin_m. Meet-point: equidistant to
 *       both walls and the cluster (where the GVG edge splits or ends).
 *     - Straight: exactly one, only when none of the above was generated;
 *       position on the bisector at min(lookahead_m, visible extent of the
 *       walls) (no meet-point ahead: keep on the edge).
 *  4. Confidence = 0.2 + 0.8 * (observed evidence items / evidence items
 *     of the model), e.g. for a TJunction: the two gap corners, the
 *     opposite wall continuous across the gap, the far wall of the branch;
 *     for Straight the visible wall extent / lookahead. Hypotheses are
 *     sorted by increasing distance.
 */
#pragma once

#include <gvgmap/laser/CWallTracker.h>
#include <gvgmap/laser/types.h>
#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/core/bits_math.h>
#include <mrpt/math/TPoint2D.h>

#include <vector>

namespace gvgmap::laser
{
struct THypothesisOptions : public mrpt::config::CLoadableOptions
{
	void loadFromConfigFile(
	    const mrpt::config::CConfigFileBase& c, const std::string& s) override;
	void saveToConfigFile(
	    mrpt::config::CConfigFileBase& c, const std::string& s) const override;

	/** Segments and events are considered up to this along distance [m]
	 * (default 6.0) */
	double lookahead_m = 6.0;
	/** Collinearity with the walls, as in TEventOptions [m] (default
	 * 0.15) */
	double wall_line_dist_tol = 0.15;
	/** [rad] (ini key wall_angle_tol_deg, default 10 deg) */
	double wall_angle_tol = mrpt::DEG2RAD(10.0);
	/** Max angle between a front wall and the corridor normal [rad] (ini
	 * key front_wall_angle_tol_deg, default 20 deg) */
	double front_wall_angle_tol = mrpt::DEG2RAD(20.0);
	/** Min fraction of the corridor width a front wall covers [1] (default
	 * 0.5) */
	double front_wall_min_overlap = 0.5;
	/** A front wall reaches a wall line within this distance [m] (default
	 * 0.15) */
	double front_wall_join_tol_m = 0.15;
	/** Min distance between a wall end and the front wall for an opening
	 * [m] (default 0.7) */
	double min_opening_m = 0.7;
	/** Min overlap of two facing gaps for a crossing, fraction of the
	 * smaller gap [1] (default 0.5) */
	double crossing_min_overlap = 0.5;
	/** Corridors wider than this are open spaces [m] (default 4.0) */
	double open_space_width_m = 4.0;
	/** Obstacle points are at least this far inside the wall lines [m]
	 * (default 0.1) */
	double obstacle_margin_m = 0.1;
	/** Obstacle pieces closer than this form one obstacle [m] (default
	 * 0.3) */
	double obstacle_cluster_dist_m = 0.3;
	/** Robot width [m] (default 0.5) */
	double robot_width_m = 0.5;
	/** Clearance wanted on each side of the robot [m] (default 0.1) */
	double safety_margin_m = 0.1;
	/** Bearing tolerance of the occlusion test [rad] (ini key
	 * occlusion_bearing_tol_deg, default 2 deg) */
	double occlusion_bearing_tol = mrpt::DEG2RAD(2.0);
};

/** An obstacle for equidistantPoint(): a line (through `a`, distance
 * measured along the unit normal `normal`, positive on the free side), a
 * point `a`, or a segment [a, b]. */
struct TGvgObstacle
{
	enum class Kind
	{
		Line,
		Point,
		Segment
	};
	Kind kind = Kind::Point;
	mrpt::math::TPoint2D a, b, normal;

	static TGvgObstacle line(
	    const mrpt::math::TPoint2D& p, const mrpt::math::TPoint2D& unitNormal)
	{
		return {Kind::Line, p, p, unitNormal};
	}
	static TGvgObstacle point(const mrpt::math::TPoint2D& p)
	{
		return {Kind::Point, p, p, {0, 0}};
	}
	static TGvgObstacle segment(
	    const mrpt::math::TPoint2D& p, const mrpt::math::TPoint2D& q)
	{
		return {Kind::Segment, p, q, {0, 0}};
	}
	/** Distance (signed for a line) and its gradient at p. */
	double distance(
	    const mrpt::math::TPoint2D& p, mrpt::math::TPoint2D* grad) const;
};

/** The point equidistant to all the obstacles (least squares on the
 * differences of distances for more than three), by Gauss-Newton from
 * `guess`. \return false when it did not converge (the returned point is
 * then the last iterate). */
bool equidistantPoint(
    const std::vector<TGvgObstacle>& obstacles,
    const mrpt::math::TPoint2D& guess, mrpt::math::TPoint2D& result);

/** Meet-point hypotheses of figure 1 from the segments, the corridor model
 * and the wall events (see the file header). Empty when the corridor is not
 * valid. */
std::vector<TMeetPointHypothesis> generateHypotheses(
    const std::vector<TLineSegment>& segs, const TCorridorEstimate& c,
    const std::vector<TWallEvent>& events, const THypothesisOptions& opt);

}  // namespace gvgmap::laser
