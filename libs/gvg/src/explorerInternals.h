/* Constants and small helpers shared by the CGvgExplorer_*.cpp files.
 * Internal to libs/gvg: not installed, not part of the API. */
#pragma once

#include <gvgmap/gvg/CGvgExplorer.h>
#include <mrpt/core/bits_math.h>
#include <mrpt/math/TPoint2D.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

namespace gvgmap::gvg::explorer_detail
{

// Wall directions for the re-visit heading (see refineHeading).
inline constexpr double kMinWallLength = 1.0;  // [m] shorter segments ignored
inline constexpr double kMinWallWeight = 2.0;  // [m] of matched walls to trust
inline const double kWallMatch = mrpt::DEG2RAD(4.0);
// obstacle points kept while accessing
inline constexpr size_t kAccessMemory = 3000;
// [m/s] safe speed below: nearly blocked
inline constexpr double kCreepSpeed = 0.1;
inline constexpr double kStuckDistance = 1.5;  // [m] see checkProgress()
inline constexpr double kStuckTime = 60;       // [s]
// watchdogs in a row with no plan: stop
inline constexpr int kPlanAttempts = 3;
// Leaving a pocket of clutter, see checkProgress(): any free cell within
// 4 m of the robot.
inline constexpr TLeaveRule kLeavePocket{4.0, 0.0};
// A robot that reaches no node and sees no new wall (kNoveltyCells cells
// of [open_spaces] cell_size, 0.1 m by default) for kWanderTime is going
// round what it has seen: stuck too.
inline constexpr double kWanderTime = 240;  // [s]
inline constexpr size_t kNoveltyCells = 30;
// [m] beyond leave_distance: a robot this far from the node it left and
// back at it has come back (it is not still leaving).
inline constexpr double kAwayDistance = 1.0;
inline constexpr int kFrontierReplans = 3;   // blocked frontier paths per trip
inline constexpr double kDropFreeRun = 1.0;  // [m] see stop()
inline constexpr double kDrivenNear = 1.0;   // [m] see drivenThrough()
inline constexpr double kDrivenStep = 0.25;  // [m] idem
inline constexpr double kSpurDepth = 0.6;    // [m] see isSpur()
inline const double kSpurRayStep = mrpt::DEG2RAD(10.0);
inline constexpr double kRetryInto = 1.5;      // [m] see startExitRetry()
inline constexpr double kRetryMaxPath = 15.0;  // [m] idem
// [rad] a node's exits closer than this are one branch (the way in too).
inline constexpr double kSameExitAngle = 0.6;
// Offset doors (see TCandidate::pairViews): the two T junctions are 0.4 m
// apart at least (the truth makes those within 0.3 m one); a pair needs
// kPairViews fresh near views, and one for every kPairShare showing one
// junction: from most viewpoints one door's branch is out of sight
// (Freiburg 079's pairs at x = 17.7 and 24.2-24.8 show in a quarter to a
// half of them; needing half kept them one node on seeds 5, 9 and 10).
inline constexpr double kPairMinSeparation = 0.4;
inline constexpr int kPairViews = 2;
inline constexpr int kPairShare = 3;
// See m_blockedFrontiers: forgotten within this of where given up [m], and
// for good after this many give-ups.
inline constexpr double kBlockedFrom = 3.0;
inline constexpr int kBlockedTries = 2;
// [m] a known node this far from a candidate or farther is another one if
// the local GVG shows a junction nearer to it (seenElsewhere())
inline constexpr double kElsewhereFrom = 0.6;
// [m] Voronoi vertices this near the robot are kept for addSeenJunctions()
inline constexpr double kSightingRange = 2.5;
// [m] beyond twice its node's clearance: frontiers this near an exit's
// way keep it (see frontierBeyond()).
inline constexpr double kFrontierBeyond = 3.0;
// An exit left at the end that points at a known node this well leads there.
inline const double kNodeBeyondAngle = mrpt::DEG2RAD(15.0);
// Or a way over the seen space, at most kNodeBeyondDetour times the
// straight distance, to a node within kNodeBeyondWayAngle of the bearing.
inline constexpr double kNodeBeyondDetour = 1.5;
inline const double kNodeBeyondWayAngle = mrpt::DEG2RAD(30.0);
// From an exit point (it may lie beside a table leg): any free cell near it.
inline constexpr TLeaveRule kLeaveExit{0.5, 0.0};
// [m] samples along the exit's way
inline constexpr double kFrontierStep = 0.1;
inline constexpr int kRetryTrips = 3;         // see planToRetry()
inline constexpr int kEdgeAmnesties = 3;      // edges given up, tried again
inline constexpr size_t kTravelWindow = 200;  // path points searched ahead
inline constexpr size_t kFrontierWindow = 50;
// corridorOf() looks for a corridor this far either side of the exit
inline const double kDropCone = mrpt::DEG2RAD(60.0);
// [m] equidistance to two obstacles
inline constexpr double kRidgeTolerance = 0.25;
// [m] nearest obstacle farther
inline constexpr double kOpenSpaceDistance = 1.5;
// A dead end this clear is a room's end seen from its door: looked around at
// before it is recorded (see control()).
inline constexpr double kLookClearance = 1.5;  // [m]
// [m] no dead end this near a pass
inline constexpr double kLookedThrough = 1.0;
// [rad] a 180 deg laser has seen all round after half a turn and a bit; a
// room's axis ends (axisJunction()) it sees only facing them: a full turn
inline const double kLookTurn = M_PI + mrpt::DEG2RAD(20.0);
inline const double kLookTurnAxis = 2 * M_PI;
// views of a dead end beyond: the GVG goes on
inline constexpr int kLookViews = 5;
// [m] beyond leave_distance: a dead end nearer is a corner of this one
inline constexpr double kLookBeyond = 0.5;
// A room's axis (see axisJunction()): its ends seen in this many views of
// the look round, this far [m] from the end looked round at (and at least
// kAxisEndMin from the junction), the way in at least this far off the axis
// [rad].
inline constexpr double kAxisEndMin = 0.4, kAxisEndMax = 3.0;
// A door off the middle of the long side: the robot goes to the nearer
// end; the axis is then from there to an end seen up to this far [m].
inline constexpr double kAxisFarEnd = 5.0;
// A junction the look's views show within this [m] of where the way in
// meets the axis is where it is (the way in is curved near the end).
inline constexpr double kAxisSnap = 0.8;
inline constexpr double kAxisWayOff = 0.6;   // [m] see axisJunction()
inline constexpr double kAxisWayInto = 1.0;  // [m] idem
// [m] the way in is taken this far out
inline constexpr double kAxisWayIn = 1.5;
inline constexpr int kAxisViews = 3;
inline const double kAxisAcross = mrpt::DEG2RAD(50.0);
inline const double kWallSearch = mrpt::DEG2RAD(15.0);  // coarse search range
inline const double kWallCoarse = mrpt::DEG2RAD(1.0);   // and its step
// A junction driven through this far from all its exits has one more.
inline const double kNewExitAngle = mrpt::DEG2RAD(55.0);
// A path leaving a node this far from the chosen exit took another one.
inline const double kOtherExitAngle = mrpt::DEG2RAD(30.0);

inline constexpr size_t kNotFound = static_cast<size_t>(-1);
// Near returns for the safety layer: kept within this distance [m], one
// per cell of this size [m].
inline constexpr double kObstacleMemory = 2.0;
inline constexpr double kObstacleCell = 0.03;
inline constexpr double kNearReturn = 1.5;  // [m] from the sensor: kept
// [m] see forgetSeenThrough()
inline constexpr double kSeenThroughMargin = 0.1;
// Escape of a pinned robot (see step()).
inline constexpr int kEscapeHeadings = 36;
inline constexpr double kEscapeDistance = 0.2;  // [m] straight move
inline constexpr double kEscapeGain = 0.02;  // [m] clearance to gain at least
inline constexpr double kEscapeSpeed = 0.1;  // [m/s]
inline constexpr double kEscapeTime = 8;     // [s] turn and move, at most
inline constexpr double kEscapeWindow = 5;   // [s] after one: no other
inline const double kEscapeAligned = mrpt::DEG2RAD(6.0);
// [m] from a known edge's path: left it
inline constexpr double kPathLost = 1.0;
inline constexpr double kPlannedArrival = 0.8;  // [m] see arriveAtPlannedNode()
// [m] a robot given up by the watchdog this near the node it left plans
// again from that node (its odometry wanders ~1 m among chairs).
inline constexpr double kReplanDistance = 2.5;
// The local GVG's target this far from the path's direction: another branch.
inline const double kTravelDeviation = mrpt::DEG2RAD(45.0);

/** Index of the first path point outside the circle (centre, radius),
 * searching forwards from `from`, or backwards from the end; npos if none.
 * Where the path crosses a node's exit circle gives the exit it used. */
inline size_t firstOutside(
    const std::vector<mrpt::math::TPoint2D>& path, size_t from,
    const mrpt::math::TPoint2D& centre, double radius, bool backwards = false)
{
	for (size_t i = 0; i + from < path.size(); i++)
	{
		const size_t k = backwards ? path.size() - 1 - i : from + i;
		if ((path[k] - centre).norm() >= radius)
			return k;
	}
	return kNotFound;
}

/** Where `path` last came into the circle of `radius` around `centre`:
 * going back from its end, the first point outside the circle after one
 * inside it; nullopt if it never was inside. */
inline std::optional<mrpt::math::TPoint2D> lastEntry(
    const std::vector<mrpt::math::TPoint2D>& path,
    const mrpt::math::TPoint2D& centre, double radius)
{
	bool inside = false;
	for (size_t k = path.size(); k-- > 0;)
	{
		const bool in = (path[k] - centre).norm() < radius;
		if (inside && !in)
			return path[k];
		inside = inside || in;
	}
	return std::nullopt;
}

inline double bearing(
    const mrpt::math::TPoint2D& from, const mrpt::math::TPoint2D& to)
{
	return std::atan2(to.y - from.y, to.x - from.x);
}

/** Type of a node from its exits, relative to the arrival heading. */
inline laser::TMeetPointType nodeType(
    const TMeetPoint& n, bool deadEnd, double arrivalHeading,
    double openSpaceClearance)
{
	using T = laser::TMeetPointType;
	const size_t degree = n.exits.size();
	if (deadEnd || degree == 1)
		return T::DeadEnd;
	if (n.clearance >= openSpaceClearance || degree >= 5)
		return T::OpenSpace;
	if (degree == 4)
		return T::Crossing;
	if (degree == 2)  // a bend (a spur dropped, see dropSpurExits())
		return mrpt::math::wrapToPi(n.exits[1].bearing - n.exits[0].bearing) > 0
		           ? T::TurnLeft
		           : T::TurnRight;
	if (degree != 3)
		return T::Unknown;
	// A branch straight on -> the corridor goes on with a branch left or
	// right; none -> the corridor ends on it.
	T t = T::TJunctionEnd;
	for (const auto& e : n.exits)
		if (std::abs(mrpt::math::wrapToPi(e.bearing - arrivalHeading)) <
		    mrpt::DEG2RAD(35.0))
			for (const auto& o : n.exits)
			{
				const double rel =
				    mrpt::math::wrapToPi(o.bearing - arrivalHeading);
				if (rel > mrpt::DEG2RAD(45.0) && rel < mrpt::DEG2RAD(135.0))
					t = T::TJunctionLeft;
				if (rel < -mrpt::DEG2RAD(45.0) && rel > -mrpt::DEG2RAD(135.0))
					t = T::TJunctionRight;
			}
	return t;
}

struct TLocalGraph
{
	std::vector<mrpt::math::TPoint2D> pts;
	std::vector<std::vector<int>> adj;
};

inline TLocalGraph buildLocalGraph(const TLocalGvg& g)
{
	TLocalGraph lg;
	std::map<std::pair<long, long>, int> index;
	auto id = [&](const mrpt::math::TPoint2D& p)
	{
		const auto key =
		    std::make_pair(std::lround(p.x * 1000), std::lround(p.y * 1000));
		const auto it = index.find(key);
		if (it != index.end())
			return it->second;
		lg.pts.push_back(p);
		lg.adj.emplace_back();
		index.emplace(key, static_cast<int>(lg.pts.size() - 1));
		return static_cast<int>(lg.pts.size() - 1);
	};
	for (const auto& [a, b] : g.edges)
	{
		const int i = id(a), j = id(b);
		if (i == j)
			continue;
		lg.adj[i].push_back(j);
		lg.adj[j].push_back(i);
	}
	return lg;
}

inline constexpr double kCentreTime = 3.0;      // [s] see step()
inline constexpr double kCentred = 0.05;        // [m] idem
inline constexpr double kShortSpur = 0.3;       // [m] see gvgTarget()
inline constexpr double kExitAimReached = 0.3;  // [m] see control()
inline const double kNeighbourExit = mrpt::DEG2RAD(60.0);  // idem
inline constexpr double kSpurPenalty = 0.3;  // [rad] see gvgTarget()

// Another exit of `n` within kNeighbourExit of exit k.
inline bool hasNeighbourExit(const TMeetPoint& n, int k)
{
	for (size_t i = 0; i < n.exits.size(); i++)
		if (static_cast<int>(i) != k &&
		    std::abs(mrpt::math::wrapToPi(
		        n.exits[i].bearing - n.exits[k].bearing)) < kNeighbourExit)
			return true;
	return false;
}

inline double angleOf(const mrpt::math::TPoint2D& d)
{
	return std::atan2(d.y, d.x);
}

// The way back to the node left (see startWayBack()): from farther than
// kWayBackFrom, over the trail since the robot was within kWayBackNear of
// it (at most kWayBackPoses poses, the way at most kWayBackLength long),
// pursued kWayBackLookahead ahead, within kWayBackTime plus its length at
// kWayBackSpeed.
inline constexpr double kWayBackFrom = 0.5;   // [m]
inline constexpr double kWayBackNear = 0.4;   // [m]
inline constexpr double kWayBackLink = 0.15;  // [m] see wayBackOverTrail()
inline constexpr size_t kWayBackPoses = 12000;
inline constexpr double kWayBackLength = 15;      // [m]
inline constexpr double kWayBackLookahead = 0.3;  // [m]
inline constexpr double kWayBackTime = 30;        // [s]
inline constexpr double kWayBackSpeed = 0.05;     // [m/s]
inline constexpr double kWayBackStall = 30;  // [s] not getting on: given up
inline const double kWayBackAligned = mrpt::DEG2RAD(15.0);

// Pure pursuit along a path (known edges, frontier trips, ways back).
struct TPathPursuit
{
	size_t nearest = 0;  //!< path point nearest to the robot
	double distance = std::numeric_limits<double>::infinity();  //!< to it
	size_t target = 0;  //!< the point `lookahead` beyond it
	double ahead = 0;   //!< path length from nearest to target [m]
};

// Searched forwards from `from`, within `window` points (a path may pass
// the same place twice).
inline TPathPursuit pursuePath(
    const std::vector<mrpt::math::TPoint2D>& path, size_t from, size_t window,
    const mrpt::math::TPoint2D& here, double lookahead)
{
	TPathPursuit r;
	r.nearest = from;
	for (size_t i = from; i < path.size() && i < from + window; i++)
		if ((path[i] - here).norm() < r.distance)
		{
			r.distance = (path[i] - here).norm();
			r.nearest = i;
		}
	r.target = r.nearest;
	while (r.target + 1 < path.size() && r.ahead < lookahead)
	{
		r.ahead += (path[r.target + 1] - path[r.target]).norm();
		r.target++;
	}
	return r;
}
}  // namespace gvgmap::gvg::explorer_detail
