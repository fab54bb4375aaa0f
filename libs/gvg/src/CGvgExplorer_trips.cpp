// CGvgExplorer: trips: the watchdog, exit retries, frontier trips,
// travel along known edges and the end of the exploration (stop).
#include <gvgmap/gvg/CGvgExplorer.h>
#include <gvgmap/gvg/explorationPlanning.h>
#include <mrpt/math/wrap2pi.h>
#include <mrpt/poses/CPose2D.h>
#include "explorerInternals.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace gvgmap::gvg
{
using mrpt::math::TPoint2D;
using mrpt::math::TPose2D;
using mrpt::math::wrapToPi;
using namespace explorer_detail;

void CGvgExplorer::checkProgress(const TPose2D& pose)
{
	const TPoint2D here(pose.x, pose.y);
	// A trip over the seen space has its own time limit; the first step
	// starts the clock.
	const bool trip = m_mode == "frontier" || m_mode == "way_back";
	if (trip || m_path.size() <= 1)
		m_noveltyTime = m_time;
	if (m_openSpaces.wallCells() >= m_noveltyWalls + kNoveltyCells)
	{
		m_noveltyWalls = m_openSpaces.wallCells();
		m_noveltyTime = m_time;
	}
	const bool wandering = m_time - m_noveltyTime > kWanderTime;
	if (!wandering &&
	    (m_path.size() <= 1 || (here - m_progressPos).norm() > kStuckDistance))
	{
		m_progressPos = here;
		m_progressTime = m_time;
		return;
	}
	if (trip || (!wandering && m_time - m_progressTime < kStuckTime))
		return;
	m_noveltyTime = m_time;
	// Going round in a pocket of clutter, or blocked: what the robot was
	// doing is given up.
	if (m_plannedEdge >= 0)
		m_avoidEdges.insert(static_cast<uint32_t>(m_plannedEdge));
	if (m_prevNode >= 0 && m_prevExit >= 0)
	{
		m_avoidExits.insert({static_cast<uint32_t>(m_prevNode), m_prevExit});
		// Left through it but never got anywhere: still unexplored.
		auto& x = m_graph.nodes[m_prevNode].exits[m_prevExit];
		if (x.edge < 0)
			x.explored = false;
	}
	if (logger)
		logger(
		    "t=" + std::to_string(static_cast<int>(m_time)) +
		    (wandering ? " no node reached nor wall seen for " +
		                     std::to_string(static_cast<int>(kWanderTime))
		               : " no progress for " +
		                     std::to_string(static_cast<int>(kStuckTime))) +
		    " s: edge and exit given up");
	m_plannedEdge = -1;
	m_travelPath.clear();
	m_progressPos = here;
	m_progressTime = m_time;
	// Away from the node it left (in a pocket it drove into, or pinned
	// among table legs on an edge): back there over its own trail first.
	if (startWayBack(pose))
		return;
	// Still by the node it left: plan again from there, over the graph
	// (other exits were left; no edge comes of this).
	if (m_prevNode >= 0 && (here - m_lastNodePos).norm() < kReplanDistance)
	{
		if (logger)
			logger("by node " + std::to_string(m_prevNode) + ": planned again");
		m_frontierTrip = true;
		arriveFromMap(static_cast<uint32_t>(m_prevNode), pose);
		return;
	}
	if (startFrontierTravel(pose) || startExitRetry(pose) ||
	    startExitReturn(pose))
	{
		m_planFailures = 0;
		return;
	}
	// No path from here over the seen space. The robot may stand in a
	// pocket of clutter longer than the plans' start disc (a passage
	// between a wall and a row of table legs, furniture seeds 2 and 3),
	// where the grid's walls, a cell thick, leave it less clearance than it
	// has: out of it over any free cell, the safety layer watching (trying
	// this only after a round of the next step left seed 3 stuck).
	if (startFrontierTravel(pose, kLeavePocket) ||
	    startExitReturn(pose, kLeavePocket))
	{
		if (logger)
			logger("planned out of a pocket of clutter");
		m_planFailures = 0;
		return;
	}
	// Or the grid, with the table legs added, leaves it no way out at all:
	// access the GVG again (gradient ascent moves it clear) and plan at the
	// next watchdog; stop after kPlanAttempts rounds in a row.
	if (++m_planFailures >= kPlanAttempts)
	{
		stop();
		return;
	}
	if (logger)
		logger("nothing planned from here: accessing the GVG again");
	accessAgain(pose.phi);
}

void CGvgExplorer::accessAgain(double heading)
{
	m_mode = "access";
	m_heading = heading;
	m_headingSet = true;
	m_turning = false;
	m_accessMemory.clear();
	m_accessTurned = 0;
	m_accessLastPhi.reset();
	m_lastTarget.reset();
}

bool CGvgExplorer::frontierBeyond(uint32_t node, int exit) const
{
	// Frontiers given up (not reached in time, paths blocked) are still
	// unseen space: an exit towards one is no dead branch. Looked for along
	// the exit's way while it is seen free (not through walls).
	const auto& n = m_graph.nodes[node];
	const double b = n.exits[exit].bearing;
	const double far = 2 * n.clearance + kFrontierBeyond;
	for (int k = 0; k * kFrontierStep <= far; k++)
	{
		const double d = k * kFrontierStep;
		const TPoint2D p(
		    n.pose.x + d * std::cos(b), n.pose.y + d * std::sin(b));
		if (d > 0 && !m_openSpaces.isFree(p.x, p.y))
			return false;
		if (d >= n.clearance &&
		    isFrontierNear(
		        m_openSpaces, p, m_opts.frontiers.goal_distance,
		        m_opts.openSpaces.free_probability))
			return true;
	}
	return false;
}

std::optional<uint32_t> CGvgExplorer::nodeBeyond(uint32_t node, int exit) const
{
	const auto& n = m_graph.nodes[node];
	const TPoint2D from(n.pose.x, n.pose.y);
	const double b = n.exits[exit].bearing;
	const double far = 2 * n.clearance + kFrontierBeyond;
	for (const auto& m : m_graph.nodes)
	{
		const TPoint2D to(m.pose.x, m.pose.y);
		const double d = (to - from).norm();
		const double off = std::abs(wrapToPi(bearing(from, to) - b));
		if (m.id == node || d < m_opts.exit_circle_radius || d > far ||
		    off > kNodeBeyondWayAngle)
			continue;
		const TPoint2D u = (to - from) * (1.0 / d);
		bool free = off <= kNodeBeyondAngle;
		for (double s = kFrontierStep; s < d && free; s += kFrontierStep)
			free = m_openSpaces.isFree(from.x + s * u.x, from.y + s * u.y);
		if (free)
			return m.id;
		// Among chairs the straight line touches a leg: a way over the seen
		// space from the exit, about as long, will do (furniture seeds 1
		// and 4 kept such an exit, 3.4 m from a node, open to the end).
		const TPoint2D start =
		    from + TPoint2D(
		               m_opts.exit_circle_radius * std::cos(b),
		               m_opts.exit_circle_radius * std::sin(b));
		const auto way = pathTo(
		    m_openSpaces, start, to, m_opts.frontiers,
		    m_opts.openSpaces.free_probability, kLeaveExit);
		if (way && way->length < kNodeBeyondDetour * d)
			return m.id;
	}
	return std::nullopt;
}

std::optional<double> CGvgExplorer::corridorOf(uint32_t node, int exit) const
{
	const auto& n = m_graph.nodes[node];
	const double far = 2 * n.clearance + kDropFreeRun;
	for (double d = -kDropCone; d <= kDropCone; d += 0.05)
	{
		const double b = n.exits[exit].bearing + d;
		bool other = false;
		for (size_t k = 0; k < n.exits.size(); k++)
			other |=
			    static_cast<int>(k) != exit &&
			    std::abs(wrapToPi(b - n.exits[k].bearing)) < kOtherExitAngle;
		if (other)
			continue;
		// As wide as the robot: not the gaps between table legs.
		if (m_openSpaces.seenFreeBand(
		        {n.pose.x, n.pose.y}, b, 0, far, m_opts.robot_radius))
			return b;
	}
	return std::nullopt;
}

bool CGvgExplorer::drivenThrough(uint32_t node, int exit) const
{
	const auto b = corridorOf(node, exit);
	if (!b)
		return false;
	// Every point of the corridor, from the exit circle to its far end,
	// near where the robot drove.
	const auto& n = m_graph.nodes[node];
	const double far = 2 * n.clearance + kDropFreeRun;
	for (double r = m_opts.exit_circle_radius; r <= far; r += kDrivenStep)
	{
		const TPoint2D p(
		    n.pose.x + r * std::cos(*b), n.pose.y + r * std::sin(*b));
		bool near = false;
		for (const auto& q : m_path)
			if ((near = std::hypot(q.x - p.x, q.y - p.y) < kDrivenNear))
				break;
		if (!near)
			return false;
	}
	return true;
}

std::optional<double> CGvgExplorer::retryCorridor(uint32_t node, int exit) const
{
	// Not tried again yet, still unexplored, with a corridor beyond it.
	if (m_retriedExits.count({node, exit}) || exit < 0 ||
	    exit >= static_cast<int>(m_graph.nodes[node].exits.size()) ||
	    m_graph.nodes[node].exits[exit].explored)
		return std::nullopt;
	return corridorOf(node, exit);
}

std::optional<TExplorationPlan> CGvgExplorer::planToRetry(uint32_t here)
{
	// An exit given up with a corridor beyond it, too far to drive to over
	// the grid: the robot goes to its node along known edges (recognising
	// the nodes on the way), and tries it from there. Three trips at most.
	std::optional<TExplorationPlan> best;
	std::pair<uint32_t, int> chosen;
	for (const auto& ne : m_avoidExits)
	{
		const auto& [node, exit] = ne;
		if (node == here || m_retryTrips[ne] >= kRetryTrips ||
		    !retryCorridor(node, exit))
			continue;
		auto avoid = m_avoidExits;
		avoid.erase(ne);
		auto plan = planNextExit(m_graph, here, m_avoidEdges, avoid);
		if (plan && plan->goal == node && plan->goalExit == exit &&
		    !plan->path.empty() && (!best || plan->length < best->length))
		{
			best = std::move(plan);
			chosen = ne;
		}
	}
	if (!best)
		return best;
	// A trip counts once, not at each node on its way.
	if (!(m_retryTrip && m_retryTrip->first == chosen &&
	      m_retryTrip->second == static_cast<int>(here)))
		m_retryTrips[chosen]++;
	m_retryTrip = std::make_pair(
	    chosen, static_cast<int>(
	                best->path.size() > 1 ? best->path[1].first : best->goal));
	return best;
}

bool CGvgExplorer::startExitRetry(const TPose2D& pose)
{
	if (!m_opts.frontiers.enabled)
		return false;
	endLook();
	// Each exit given up with a corridor beyond it is tried once more,
	// driving into the corridor over the seen free space.
	for (const auto& [node, exit] : m_avoidExits)
	{
		const auto& n = m_graph.nodes[node];
		const auto b = retryCorridor(node, exit);
		if (!b)
			continue;
		const double into = n.clearance + kRetryInto;
		const TPoint2D target(
		    n.pose.x + into * std::cos(*b), n.pose.y + into * std::sin(*b));
		auto path = pathTo(
		    m_openSpaces, {pose.x, pose.y}, target, m_opts.frontiers,
		    m_opts.openSpaces.free_probability);
		// Far: the odometry drifts on the way (no node is recognised on a
		// trip over the grid), and an edge to a node mistaken for another
		// would bend the whole layout.
		if (!path || path->length > kRetryMaxPath)
			continue;
		beginRetryTrip(
		    node, exit, *b, std::move(*path),
		    "tried again over the seen space");
		return true;
	}
	return false;
}

bool CGvgExplorer::startExitReturn(const TPose2D& pose, const TLeaveRule& leave)
{
	if (!m_opts.frontiers.enabled)
		return false;
	endLook();
	// The last resort before stopping with exits left that the graph no
	// longer leads to (its edges there given up): the nearest one over the
	// seen free space, whatever the distance, once each. Its node is where
	// the map has it, so the drift makes this a worse start than a retry.
	// One grid path per node (to the node), for its first such exit.
	std::optional<TFrontierPath> best;
	std::pair<uint32_t, int> chosen;
	for (const auto& n : m_graph.nodes)
	{
		int exit = -1;
		for (size_t k = 0; k < n.exits.size() && exit < 0; k++)
			if (!n.exits[k].explored &&
			    !m_retriedExits.count({n.id, static_cast<int>(k)}))
				exit = static_cast<int>(k);
		if (exit < 0)
			continue;
		auto path = pathTo(
		    m_openSpaces, {pose.x, pose.y}, {n.pose.x, n.pose.y},
		    m_opts.frontiers, m_opts.openSpaces.free_probability, leave);
		if (path && (!best || path->length < best->length))
		{
			best = std::move(path);
			chosen = {n.id, exit};
		}
	}
	if (!best)
		return false;
	const auto& [node, exit] = chosen;
	beginRetryTrip(
	    node, exit, m_graph.nodes[node].exits[exit].bearing, std::move(*best),
	    "out of reach over the graph: driven to over the seen space");
	return true;
}

void CGvgExplorer::beginRetryTrip(
    uint32_t node, int exit, double bearing, TFrontierPath path,
    const std::string& why)
{
	const auto& n = m_graph.nodes[node];
	m_retriedExits.insert({node, exit});
	if (logger)
		logger(
		    "t=" + std::to_string(static_cast<int>(m_time)) + " exit " +
		    std::to_string(static_cast<int>(mrpt::RAD2DEG(bearing))) +
		    " of node " + std::to_string(node) + " " + why);
	m_frontier = std::move(path);
	beginFrontierMode(kFrontierReplans);  // blocked: no other plan
	m_retry = true;
	m_retryPassed = false;
	m_retryBearing = bearing;
	m_frontierTrip = false;
	// The edge found will start at that node, through that exit.
	m_prevNode = static_cast<int>(node);
	m_prevExit = exit;
	m_lastNodePos = TPoint2D(n.pose.x, n.pose.y);
	m_wentAway = false;
}

bool CGvgExplorer::isSpur(uint32_t node, int exit) const
{
	// The seen free depth along the exit (the deepest of rays +-20 deg
	// about it): a branch needs room beyond the node's disc for an edge
	// longer than the truth's spurs (0.6 m). Over seeds 1-10 the pockets at
	// Freiburg 079's corridor end reach 0.46 m beyond it at most, Intel's
	// small rooms behind a door 0.76 m at least.
	const auto& n = m_graph.nodes[node];
	const double far = n.clearance + kSpurDepth + kFrontierStep;
	std::vector<double> depths;
	for (int r = -2; r <= 2; r++)
	{
		const double b = n.exits[exit].bearing + r * kSpurRayStep;
		double d = 0;
		while (d < far && m_openSpaces.isFree(
		                      n.pose.x + (d + kFrontierStep) * std::cos(b),
		                      n.pose.y + (d + kFrontierStep) * std::sin(b)))
			d += kFrontierStep;
		depths.push_back(d);
	}
	return *std::max_element(depths.begin(), depths.end()) <
	       n.clearance + kSpurDepth;
}

void CGvgExplorer::dropSpurExits()
{
	// A junction's exit the robot left by and came back through without
	// reaching a meet-point and without an edge: no branch (a room's corner,
	// or the way the robot came in from its start in a room: Freiburg 079's
	// first room, recorded as a junction of three on 5 seeds of 30).
	for (const auto& [node, bearing] : m_cameBackExits)
	{
		auto& n = m_graph.nodes[node];
		const auto it = std::find_if(
		    n.exits.begin(), n.exits.end(),
		    [b = bearing](const TExit& e) { return e.bearing == b; });
		if (it == n.exits.end() || it->edge >= 0 || n.exits.size() < 3)
			continue;
		if (logger)
			logger(
			    "node " + std::to_string(node) + ": exit " +
			    std::to_string(static_cast<int>(mrpt::RAD2DEG(bearing))) +
			    " came back through, reaching nothing: dropped");
		n.exits.erase(it);
		exitsChanged(n, false);
	}
	// Two exits of a node whose edges reach the same exit of one other node
	// are one branch driven twice: one of them is a spur into a pocket (the
	// robot went in, turned round or was pinned, and came out by the real
	// branch). The one that is a pocket (isSpur()) is dropped (Freiburg
	// 079's corridor end, where the truth has a bend). Not in open spaces:
	// there a branch to a room's far end is as shallow and real.
	auto farEnd = [&](uint32_t node, int edge)
	{
		const auto& e = m_graph.edges[edge];
		return e.from == node ? e.to : e.from;
	};
	for (bool changed = true; changed;)
	{
		changed = false;
		for (auto& n : m_graph.nodes)
			for (size_t a = 0; a < n.exits.size() && !changed &&
			                   n.clearance < m_opts.open_space_clearance;
			     a++)
				for (size_t b = a + 1; b < n.exits.size() && !changed; b++)
				{
					const int ea = n.exits[a].edge, eb = n.exits[b].edge;
					if (ea < 0 || eb < 0 || ea == eb)
						continue;
					const uint32_t m = farEnd(n.id, ea);
					if (m == n.id || farEnd(n.id, eb) != m)
						continue;
					// Both entered m: its exits hold at most one of the two.
					int atM = 0;
					for (const auto& x : m_graph.nodes[m].exits)
						atM += x.edge == ea || x.edge == eb;
					if (atM > 1)
						continue;  // two branches: a loop of two edges
					const bool ca = isSpur(n.id, static_cast<int>(a));
					const bool cb = isSpur(n.id, static_cast<int>(b));
					if (ca == cb)
						continue;
					const size_t spur = ca ? a : b;
					if (logger)
						logger(
						    "node " + std::to_string(n.id) + ": exit " +
						    std::to_string(static_cast<int>(
						        mrpt::RAD2DEG(n.exits[spur].bearing))) +
						    " and another reach node " + std::to_string(m) +
						    " the same way: a spur, dropped");
					n.exits.erase(n.exits.begin() + spur);
					exitsChanged(n, n.type == laser::TMeetPointType::DeadEnd);
					changed = true;
				}
	}
}

void CGvgExplorer::stop()
{
	m_done = true;
	m_mode = "done";
	dropSpurExits();
	if (!m_opts.frontiers.enabled)
		return;
	// An exit left (given up, or at a node the planner can no longer
	// reach) that leads straight to a known node through seen space (two
	// nodes of one open space, the GVG between them never driven): a
	// branch, and nothing unseen beyond it. Or one whose corridor the robot
	// drove through all the same (it came in from elsewhere, the junction
	// seen 0.6 m off where it is: furniture seed 10): nothing is left to
	// explore that way.
	for (auto& n : m_graph.nodes)
		for (size_t k = 0; k < n.exits.size(); k++)
		{
			const int exit = static_cast<int>(k);
			if (n.exits[k].explored)
				continue;
			std::string why;
			if (const auto to = nodeBeyond(n.id, exit))
				why = "leads to node " + std::to_string(*to) + " in seen space";
			else if (!frontierBeyond(n.id, exit) && drivenThrough(n.id, exit))
				why = "has its corridor driven through";
			else
				continue;
			n.exits[k].explored = true;
			if (logger)
				logger(
				    "node " + std::to_string(n.id) + ": exit " +
				    std::to_string(
				        static_cast<int>(mrpt::RAD2DEG(n.exits[k].bearing))) +
				    " " + why + ": explored");
		}
	// No frontier is left, and no exit left is reachable any more, over the
	// graph or the seen space: the space beyond an exit given up (the robot
	// set off through it twice and the GVG led elsewhere) or never reached
	// (between table legs) is seen. It was no branch: dropped, so that the
	// map does not claim a way on.
	// Kept (unexplored) when the free space goes on, as wide as the robot,
	// around its bearing and away from the other exits, well beyond the
	// node's disc: a corridor the robot could not enter (its bearing may be
	// off); or when unseen space lies along it.
	std::map<uint32_t, std::vector<int>> drop;
	for (const auto& n : m_graph.nodes)
		for (size_t k = 0; k < n.exits.size(); k++)
		{
			const int exit = static_cast<int>(k);
			if (!n.exits[k].explored && !corridorOf(n.id, exit) &&
			    !frontierBeyond(n.id, exit))
				drop[n.id].push_back(exit);
		}
	for (auto& [node, exits] : drop)
	{
		auto& n = m_graph.nodes[node];
		std::sort(exits.rbegin(), exits.rend());
		for (int k : exits)
		{
			if (logger)
				logger(
				    "node " + std::to_string(node) + ": exit " +
				    std::to_string(
				        static_cast<int>(mrpt::RAD2DEG(n.exits[k].bearing))) +
				    " left in seen space: dropped");
			n.exits.erase(n.exits.begin() + k);
		}
		exitsChanged(n, n.type == laser::TMeetPointType::DeadEnd);
	}
	addSeenJunctions();
	m_avoidExits.clear();
}

bool CGvgExplorer::lookedThrough(const TPoint2D& p) const
{
	for (const auto& q : m_lookedThrough)
		if ((p - q).norm() < kLookedThrough)
			return true;
	return false;
}

void CGvgExplorer::endLook()
{
	m_look.reset();
	m_lookDeadEnds.clear();
	m_lookAxisEnds.clear();
	m_lookJunctions.clear();
	m_passedThrough = false;
}

bool CGvgExplorer::startFrontierTravel(
    const TPose2D& pose, const TLeaveRule& leave)
{
	if (!m_opts.frontiers.enabled)
		return false;
	endLook();  // a re-plan (watchdog, no exit left) ends a look round
	m_frontier = nearestFrontier(
	    m_openSpaces, {pose.x, pose.y}, m_opts.frontiers,
	    m_opts.openSpaces.free_probability, frontiersToForget({pose.x, pose.y}),
	    leave);
	if (!m_frontier)
		return false;
	m_frontierLeave = leave;
	if (logger)
		logger(
		    "t=" + std::to_string(static_cast<int>(m_time)) +
		    " no exit left: frontier at (" +
		    std::to_string(m_frontier->frontier.x) + ", " +
		    std::to_string(m_frontier->frontier.y) + "), " +
		    std::to_string(m_frontier->length) + " m away");
	beginFrontierMode(0);
	m_frontierTrip = true;
	return true;
}

void CGvgExplorer::beginFrontierMode(int replansUsed)
{
	m_mode = "frontier";
	m_frontierReplans = replansUsed;
	m_frontierIndex = 0;
	m_frontierStart = m_frontierChecked = m_time;
	m_candidate.reset();
	m_challenger.reset();
	m_travelPath.clear();
	m_turning = false;
}

std::vector<TPoint2D> CGvgExplorer::frontiersToForget(
    const TPoint2D& here) const
{
	auto forget = m_forgetFrontiers;
	for (const auto& b : m_blockedFrontiers)
		if (b.tries >= kBlockedTries || (here - b.from).norm() < kBlockedFrom)
			forget.push_back(b.frontier);
	return forget;
}

void CGvgExplorer::endFrontierTravel(const TPose2D& pose, bool blocked)
{
	// Whether reached, seen from afar or given up: not chosen again (given
	// up on blocked paths: not from here).
	const TPoint2D f = m_frontier->frontier;
	const TPoint2D here(pose.x, pose.y);
	if (!m_retry && !blocked)
		m_forgetFrontiers.push_back(f);
	if (!m_retry && blocked)
	{
		auto b = std::find_if(
		    m_blockedFrontiers.begin(), m_blockedFrontiers.end(),
		    [&](const TBlockedFrontier& x) {
			    return (x.frontier - f).norm() < m_opts.frontiers.forget_radius;
		    });
		if (b == m_blockedFrontiers.end())
			b = m_blockedFrontiers.insert(
			    m_blockedFrontiers.end(), {f, here, 0});
		b->from = here;
		b->tries++;
	}
	m_frontier.reset();
	// Access the GVG here, heading on towards the unseen space (along the
	// corridor of an exit tried again).
	accessAgain(
	    m_retry ? m_retryBearing : std::atan2(f.y - pose.y, f.x - pose.x));
	// Along a corridor tried again, face it first: the laser sees only
	// ahead, and the GVG branch chosen is the one in view.
	m_turning = m_retry;
	m_retry = false;
}

void CGvgExplorer::frontierStep(const TPose2D& pose, double& v, double& w)
{
	const TPoint2D here(pose.x, pose.y);
	if (m_turning)
	{
		// The safety layer stopped the robot: an obstacle the grid does not
		// hold (a table leg between rays). Into the plan with it, and again.
		m_turning = false;
		// They are kept in the odometry frame, the grid in the corrected
		// one.
		const mrpt::poses::CPose2D correction(m_correction);
		for (const auto& [cell, p] : m_nearObstacles)
		{
			TPoint2D q;
			correction.composePoint(p.x, p.y, q.x, q.y);
			m_openSpaces.addWall(q.x, q.y);
		}
		const TPoint2D f = m_frontier->frontier;
		auto again = ++m_frontierReplans <= kFrontierReplans
		                 ? nearestFrontier(
		                       m_openSpaces, here, m_opts.frontiers,
		                       m_opts.openSpaces.free_probability,
		                       frontiersToForget(here), m_frontierLeave)
		                 : std::nullopt;
		if (logger)
			logger(
			    "frontier path blocked: " +
			    std::string(again ? "planned again" : "given up"));
		if (!again)
		{
			endFrontierTravel(pose, true);
			return;
		}
		m_frontier = again;
		m_frontierIndex = 0;
		if ((again->frontier - f).norm() > m_opts.frontiers.forget_radius)
			m_frontierStart = m_time;  // another frontier: its own time
	}
	const auto& path = m_frontier->path;
	const bool late =
	    m_time - m_frontierStart > m_opts.frontiers.max_travel_time;
	bool seen = false;
	if (m_retry && !m_retryPassed &&
	    (here - m_lastNodePos).norm() < m_opts.exit_circle_radius)
	{
		m_retryPassed = true;  // the edge's path starts here
		m_edgePath.clear();
		m_travelled = 0;
	}
	if (!m_retry && m_time - m_frontierChecked > 2.0)
	{
		m_frontierChecked = m_time;
		seen = !isFrontierNear(
		    m_openSpaces, m_frontier->frontier, m_opts.frontiers.goal_distance,
		    m_opts.openSpaces.free_probability);
	}
	if ((path.back() - here).norm() < 0.3 || late || seen)
	{
		if (logger)
			logger(
			    std::string("frontier ") +
			    (late   ? "given up"
			     : seen ? "seen"
			            : "reached") +
			    " at (" + std::to_string(pose.x) + ", " +
			    std::to_string(pose.y) + "): accessing the GVG");
		endFrontierTravel(pose, false);
		return;
	}
	// Pure pursuit of the path point `lookahead` beyond the nearest one.
	const auto at = pursuePath(
	    path, m_frontierIndex, kFrontierWindow, here, m_opts.lookahead);
	m_frontierIndex = at.nearest;
	const double c = std::cos(pose.phi), s = std::sin(pose.phi);
	const TPoint2D d = path[at.target] - here;
	steerTowards({c * d.x + s * d.y, -s * d.x + c * d.y}, m_opts, v, w);
}

bool CGvgExplorer::arriveAtPlannedNode(const TPose2D& pose)
{
	// At the end of a known edge's recorded path and no meet-point
	// confirmed: the node it leads to is here, where the map has it (a
	// junction passed without seeing it again would send the robot round
	// and round). No position fix comes of it, the walls still give the
	// heading.
	m_travelEndReached = false;
	if (m_plannedEdge < 0 || m_prevNode < 0)
		return false;
	const auto& e = m_graph.edges[m_plannedEdge];
	const uint32_t far =
	    e.from == static_cast<uint32_t>(m_prevNode) ? e.to : e.from;
	const auto& n = m_graph.nodes[far];
	if (std::hypot(n.pose.x - pose.x, n.pose.y - pose.y) > kPlannedArrival)
		return false;
	if (logger)
		logger(
		    "end of edge " + std::to_string(m_plannedEdge) +
		    " reached: at node " + std::to_string(far) + " from the map");
	arriveFromMap(far, pose);
	return true;
}

void CGvgExplorer::arriveFromMap(uint32_t node, const TPose2D& pose)
{
	const auto& n = m_graph.nodes[node];
	TCandidate c;
	c.position = TPoint2D(n.pose.x, n.pose.y);
	for (const auto& x : n.exits)
		c.exits.push_back(x.bearing);
	c.clearance = n.clearance;
	c.deadEnd = n.type == laser::TMeetPointType::DeadEnd;
	c.seen = c.seenNear = m_opts.min_observations;
	m_mode = "follow";
	arrive(c, pose);
	m_candidate.reset();
	m_challenger.reset();
}

std::optional<TPoint2D> CGvgExplorer::travelTarget(const TPose2D& pose)
{
	// The path point `lookahead` beyond the nearest one (searched forwards:
	// the path may pass here twice); none near: the robot has left it.
	const auto at = pursuePath(
	    m_travelPath, m_travelIndex, kTravelWindow, {pose.x, pose.y},
	    m_opts.lookahead);
	m_travelIndex = at.nearest;
	if (at.distance > kPathLost || at.ahead < 0.1)
	{
		m_travelEndReached = at.distance <= kPathLost;
		m_travelPath.clear();  // off it, or at its end: the GVG again
		return std::nullopt;
	}
	return m_travelPath[at.target];
}

}  // namespace gvgmap::gvg
