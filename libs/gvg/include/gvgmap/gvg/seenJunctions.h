/* gvgmap: junctions the robot saw but did not record. Every local GVG
 * shows the Voronoi vertices around the robot; gathered over a run, those
 * seen again and again at one place, with the branches most views agree
 * on, are junctions, whether or not the robot stopped on them: two
 * junctions 0.5-1.5 m apart are one node on most runs (the second is
 * taken for the first). CGvgExplorer and CGvgBuilder keep the sightings
 * and add such junctions to their graph at the end (addSeenJunctions()). */
#pragma once

#include <gvgmap/gvg/TGvgGraph.h>
#include <gvgmap/gvg/localGvg.h>
#include <mrpt/core/bits_math.h>
#include <mrpt/math/TPoint2D.h>
#include <mrpt/math/TPose2D.h>

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

namespace gvgmap::gvg
{
/** A Voronoi vertex of degree >= 3 of one local GVG (odometry frame), with
 * the bearings of the branches leaving it (empty when it was merged with
 * two or more others and whose branch is whose is unknown). */
struct TJunctionSighting
{
	mrpt::math::TPoint2D at;
	std::vector<double> branches;  //!< [rad], odometry frame
	double clearance = 0;          //!< [m]
	double time = 0;               //!< [s]
};

/** Appends the vertices of degree >= 3 of `gvg` (robot frame, the robot at
 * `robot`) within `range` [m] of the robot: one merged pair's two vertices
 * each with the branches nearer to it (splitOffsetPair()), three or more
 * merged ones without branches. */
void addSightings(
    std::vector<TJunctionSighting>& out, const TLocalGvg& gvg,
    const mrpt::math::TPose2D& robot, double range, double time);

/** Sightings of one place: each joined the group whose mean was within
 * `radius` (the nearest), or started one. */
struct TSightingGroup
{
	mrpt::math::TPoint2D mean{0, 0};
	std::vector<size_t> views;  //!< indices of the sightings
};

/** The groups of `sightings`, in their order (each joins the nearest group
 * whose mean is within `radius`, else starts a new one), largest first. */
std::vector<TSightingGroup> groupSightings(
    const std::vector<TJunctionSighting>& sightings, double radius);

/** The branches of the junction seen in `views`: the bearings (within
 * `angle` of each other, averaged) on which at least `share` of the views
 * that have branches agree. nullopt when fewer than `minVoters` views have
 * branches, or when they agree on fewer than 3 or more than 4 (five or
 * more: the views do not show one junction). */
std::optional<std::vector<double>> voteBranches(
    const std::vector<TJunctionSighting>& sightings,
    const std::vector<size_t>& views, int minVoters, double share,
    double angle);

/** Inserts the junction `p` (its pose and exits set; exits[back] leads to
 * node `near`, exits[on], if >= 0, goes on the way node near's `exit` went)
 * into the edge leaving `near` through `exit`: that edge now ends at p (its
 * relative pose and polyline moved to p's frame, its length shortened by
 * the gap) and a new edge joins near's `exit` to p's `back`. Returns p's
 * id. */
uint32_t insertJunction(
    TGvgGraph& g, uint32_t near, int exit, TMeetPoint p, int back, int on);

/** Moves node `id` to `pose` (odometry frame): the relative poses of its
 * edges, and the polylines of those that start there, re-expressed. */
void moveNode(TGvgGraph& g, uint32_t id, const mrpt::math::TPose2D& pose);

struct TSeenJunctionParams
{
	/** Views a group needs, and views with branches (5; 0: off) */
	int views = 5;
	double cluster = 0.3;      //!< [m] sightings of one place
	double minDistance = 0.5;  //!< [m] from the nearest recorded node
	/** [m] the same for a group whose ways are others than that node's
	 * exits, seen at least as often as the node's own (0.3: cluster) */
	double minDistanceOtherWays = 0.3;
	/** [m] the same as maxDistance, within candidateRadius of a junction
	 * candidate the robot dropped (0: as maxDistance) */
	double candidateMaxDistance = 3.0;
	double candidateRadius = 0.5;  //!< [m]
	double maxDistance = 1.5;      //!< [m] idem (the re-visit gate + cluster)
	/** Views it needs, as a share of the nearest node's own (its group) */
	double share = 0.5;
	double branchShare = 0.4;  //!< of the views with branches
	double branchAngle = mrpt::DEG2RAD(30.0);
	/** A branch and an exit this near in bearing are the same way */
	double linkAngle = mrpt::DEG2RAD(45.0);
	/** [m] where the edge split goes on, beyond the new junction */
	double linkBeyond = 1.0;
	bool restoreBends = true;  //!< bends seen as junctions get a branch
	/** A junction node is moved to a group seen this many times as often
	 * as its own views, within the distances above (0: never) */
	double relocateShare = 2.0;
	/** Two open-space junction nodes within mergeDistance: the one whose own
	 * views are 1 / mergeShare of the other's or fewer is merged into it
	 * (mergeWeakJunctions(); 0: never) */
	double mergeShare = 3.0;
	double mergeDistance = 1.5;  //!< [m]
	/** The same for any two junction nodes (0: never) */
	double mergeAnyShare = 5.0;
	double mergeAnyDistance = 1.0;  //!< [m]
	/** The same within mergeAnyDistance for two junction nodes with the
	 * same branches (as many exits, paired within linkAngle), one with
	 * mergeSameShare times the other's views (0: never) */
	double mergeSameShare = 1.0;
};

/** Whether branch `exit` of node `node` of `g` (its other exits set) can be
 * marked explored: e.g. no unseen space lies along it. */
using TBranchCheck =
    std::function<bool(const TGvgGraph& g, uint32_t node, int exit)>;

struct TSeenJunctionChanges
{
	std::vector<uint32_t> added;  //!< new nodes
	std::vector<uint32_t> bends;  //!< bends that became junctions
	std::vector<uint32_t> moved;  //!< junctions placed off, moved
};

/** At the end of a run:
 *  - each bend (a node of two exits) whose own group (the largest within
 *    minDistance) shows three branches, two of them its exits, gets the
 *    third (explored) if `bendCheck` allows it;
 *  - each group of `views` views or more, minDistance to maxDistance from
 *    the nearest node, a junction, with `share` of that node's own views
 *    and 3 or 4 branches, one back to it (linkAngle), that node's exit
 *    towards it, and one along which the edge through that exit goes on
 *    (linkBeyond beyond the group), becomes a node inserted into that edge
 *    (insertJunction()) if `newCheck` allows each of its other branches.
 *    From minDistanceOtherWays on instead of minDistance when its branches
 *    are as many as the node's exits but other ways, and it is seen at
 *    least as often as the node's own group with its ways; up to
 *    candidateMaxDistance instead of maxDistance within candidateRadius of
 *    one of `dropped` (where the robot saw a junction candidate and drove
 *    past it without enough branch votes). Repeated until no group is
 *    added: a junction beyond one added is judged from it;
 *  - a junction node beside a group seen relocateShare times as often as
 *    its own views, minDistance to maxDistance away, no node within
 *    minDistance of it, whose branches all match the node's exits
 *    (linkAngle), is moved there (moveNode()): it was placed off.
 * `retype` sets a node's degree and type from its exits. */
TSeenJunctionChanges addSeenJunctions(
    TGvgGraph& g, const std::vector<TJunctionSighting>& sightings,
    const TSeenJunctionParams& params, const TBranchCheck& newCheck,
    const TBranchCheck& bendCheck,
    const std::function<void(TMeetPoint&)>& retype,
    const std::vector<mrpt::math::TPoint2D>& dropped = {});

/** Merges node `drop` into node `keep` (both in `g`): the edges between
 * them are removed, drop's other edges end at keep instead (relative poses
 * and polylines re-expressed), each through keep's exit in its direction
 * (within `linkAngle`, the first free one) or a new exit; then `drop` is
 * erased and the node and edge ids above it are shifted down. */
void mergeNodes(TGvgGraph& g, uint32_t keep, uint32_t drop, double linkAngle);

/** At the end of a run, after addSeenJunctions(): junction nodes that are
 * the shadow of a nearby one seen far more often are merged into it
 * (mergeNodes()), weakest first:
 *  - two open-space nodes within mergeDistance, one with mergeShare times
 *    the other's own views (the largest group within minDistance): in a
 *    wide open space the local GVG of a 180 deg laser shows vertices that
 *    come and go with what is in view, and the robot records some beside
 *    the one the views keep showing (Intel's crossing of wide corridors at
 *    (30.2, 28.0));
 *  - any two within mergeAnyDistance, with mergeAnyShare times the views: a
 *    junction recorded 0.6-0.7 m off beside the one added where it was
 *    seen most (addSeenJunctions());
 *  - any two within mergeAnyDistance with the same branches (as many exits,
 *    paired within linkAngle) and mergeSameShare times the views: one
 *    junction recorded twice, 0.6 m apart (Intel's T at (30.8, 15.5)).
 * Returns the positions (odometry frame) of the nodes merged away;
 * `retype` is called on the nodes kept. */
std::vector<mrpt::math::TPoint2D> mergeWeakJunctions(
    TGvgGraph& g, const std::vector<TJunctionSighting>& sightings,
    const TSeenJunctionParams& params,
    const std::function<void(TMeetPoint&)>& retype);

}  // namespace gvgmap::gvg
