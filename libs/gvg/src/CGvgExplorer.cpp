#include <gvgmap/gvg/CGvgExplorer.h>
#include <gvgmap/gvg/explorationPlanning.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/exceptions.h>
#include <mrpt/math/wrap2pi.h>
#include <mrpt/poses/CPose2D.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace gvgmap::gvg
{
using mrpt::math::TPoint2D;
using mrpt::math::TPose2D;
using mrpt::math::wrapToPi;

TExplorerOptions::TExplorerOptions()
{
	// The robot (0.25 m radius) passes 0.9 m doors: keep their GVG.
	localGvg.min_clearance = 0.35;
	// Far returns only lengthen the Voronoi edges to check (the cost of the
	// local GVG); the control needs the next few metres.
	filter.max_use_range = 10.0;
}

void TExplorerOptions::loadFromConfigFile(
    const mrpt::config::CConfigFileBase& c, const std::string& s)
{
	filter.loadFromConfigFile(c, "scan_filter");
	segmentation.loadFromConfigFile(c, "segmentation");
	localGvg.loadFromConfigFile(c, "local_gvg");
	heading.loadFromConfigFile(c, "heading_correction");
	scanMatching.loadFromConfigFile(c, "scan_matching");
	openSpaces.loadFromConfigFile(c, "open_spaces");
	frontiers.loadFromConfigFile(c, "frontiers");
	layout.loadFromConfigFile(c, "layout");
	MRPT_LOAD_CONFIG_VAR(max_v, double, c, s);
	MRPT_LOAD_CONFIG_VAR(max_w, double, c, s);
	MRPT_LOAD_CONFIG_VAR(lookahead, double, c, s);
	MRPT_LOAD_CONFIG_VAR(arrive_distance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(leave_distance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(same_node_distance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(node_position_sigma, double, c, s);
	MRPT_LOAD_CONFIG_VAR(node_heading_sigma_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(odometry_drift, double, c, s);
	MRPT_LOAD_CONFIG_VAR(odometry_heading_drift_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(detect_distance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(turn_in_place_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(safety_distance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(robot_radius, double, c, s);
	MRPT_LOAD_CONFIG_VAR(open_space_clearance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(min_observations, int, c, s);
	MRPT_LOAD_CONFIG_VAR(track_distance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(recompute_travel, double, c, s);
	MRPT_LOAD_CONFIG_VAR(recompute_rotation_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(near_distance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(exit_circle_radius, double, c, s);
	ASSERT_GT_(max_v, 0.0);
	ASSERT_GT_(max_w, 0.0);
	ASSERT_GT_(lookahead, 0.0);
}

void TExplorerOptions::saveToConfigFile(
    mrpt::config::CConfigFileBase& c, const std::string& s) const
{
	filter.saveToConfigFile(c, "scan_filter");
	segmentation.saveToConfigFile(c, "segmentation");
	localGvg.saveToConfigFile(c, "local_gvg");
	heading.saveToConfigFile(c, "heading_correction");
	scanMatching.saveToConfigFile(c, "scan_matching");
	openSpaces.saveToConfigFile(c, "open_spaces");
	frontiers.saveToConfigFile(c, "frontiers");
	layout.saveToConfigFile(c, "layout");
	MRPT_SAVE_CONFIG_VAR_COMMENT(max_v, "[m/s] exploration speed");
	MRPT_SAVE_CONFIG_VAR_COMMENT(max_w, "[rad/s] turn rate limit");
	MRPT_SAVE_CONFIG_VAR_COMMENT(lookahead, "[m] pursuit point along the GVG");
	MRPT_SAVE_CONFIG_VAR_COMMENT(arrive_distance, "[m] at a meet-point");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    leave_distance, "[m] the node just left is ignored nearer than this");
	MRPT_SAVE_CONFIG_VAR_COMMENT(same_node_distance, "[m] re-visit gate");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    node_position_sigma, "[m] error of a re-visited meet-point position");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    node_heading_sigma_deg,
	    "[deg] error of the heading measured on a re-visit (walls)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    odometry_drift, "[m/m] position drift of the corrected odometry");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    odometry_heading_drift_deg,
	    "[deg/m] heading drift of the corrected odometry");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    detect_distance, "[m] meet-points tracked nearer");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    turn_in_place_deg, "[deg] rotate in place above");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    safety_distance, "[m] slow down nearer to obstacles");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    robot_radius, "[m] footprint: no speed into what is nearer ahead");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    open_space_clearance, "[m] nodes with this clearance are open_space");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    min_observations, "scans that must see a meet-point before arrival");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    track_distance, "[m] same meet-point across scans");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    near_distance,
	    "[m] a meet-point must be seen this near before arrival");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    exit_circle_radius, "[m] circle whose GVG crossings are the exits");
}

void steerTowards(
    const TPoint2D& t, const TExplorerOptions& o, double& v, double& w)
{
	const double d = t.norm();
	const double alpha = std::atan2(t.y, t.x);
	if (d < 1e-3)
	{
		v = w = 0;
		return;
	}
	if (std::abs(alpha) > mrpt::DEG2RAD(o.turn_in_place_deg))
	{
		v = 0;
		w = std::clamp(1.5 * alpha, -o.max_w, o.max_w);
		return;
	}
	// Slow down on the last metre (the target stops on meet-points).
	v = std::min(o.max_v, 0.6 * d + 0.05) * std::cos(alpha);
	w = std::clamp(
	    2 * v * std::sin(alpha) / std::max(d, 0.2) + 0.5 * alpha, -o.max_w,
	    o.max_w);
}

namespace
{
// Wall directions for the re-visit heading (see refineHeading).
constexpr double kMinWallLength = 1.0;  // [m] shorter segments ignored
constexpr double kMinWallWeight = 2.0;  // [m] of matched walls to trust
const double kWallMatch = mrpt::DEG2RAD(4.0);
constexpr size_t kAccessMemory = 3000;
constexpr double kCreepSpeed = 0.1;  // [m/s] safe speed below: nearly blocked
constexpr double kStuckDistance = 1.5;  // [m] see checkProgress()
constexpr double kStuckTime = 60;       // [s]
constexpr int kPlanAttempts = 3;        // watchdogs in a row with no plan: stop
// Leaving a pocket of clutter, see checkProgress(): any free cell within
// 4 m of the robot.
constexpr TLeaveRule kLeavePocket{4.0, 0.0};
// A robot that reaches no node and sees no new wall (kNoveltyCells cells
// of [open_spaces] cell_size, 0.1 m by default) for kWanderTime is going
// round what it has seen: stuck too.
constexpr double kWanderTime = 240;  // [s]
constexpr size_t kNoveltyCells = 30;
// [m] beyond leave_distance: a robot this far from the node it left and
// back at it has come back (it is not still leaving).
constexpr double kAwayDistance = 1.0;
constexpr int kFrontierReplans = 3;   // blocked frontier paths per trip
constexpr double kDropFreeRun = 1.0;  // [m] see stop()
constexpr double kSpurDepth = 0.6;    // [m] see isSpur()
const double kSpurRayStep = mrpt::DEG2RAD(10.0);
constexpr double kRetryInto = 1.5;      // [m] see startExitRetry()
constexpr double kRetryMaxPath = 15.0;  // [m] idem
// [rad] a node's exits closer than this are one branch (the way in too).
constexpr double kSameExitAngle = 0.6;
// Offset doors (see TCandidate::pairViews): the two T junctions are 0.4 m
// apart at least (the truth makes those within 0.3 m one); a pair needs
// this many fresh near views, at least as many as those showing one
// junction (Freiburg 079's second pair shows in about half of them).
constexpr double kPairMinSeparation = 0.4;
constexpr int kPairViews = 2;
// See m_blockedFrontiers: forgotten within this of where given up [m], and
// for good after this many give-ups.
constexpr double kBlockedFrom = 3.0;
constexpr int kBlockedTries = 2;
// [m] a known node this far from a candidate or farther is another one if
// the local GVG shows a junction nearer to it (seenElsewhere())
constexpr double kElsewhereFrom = 0.6;
// [m] beyond twice its node's clearance: frontiers this near an exit's
// way keep it (see frontierBeyond()).
constexpr double kFrontierBeyond = 3.0;
// An exit left at the end that points at a known node this well leads there.
const double kNodeBeyondAngle = mrpt::DEG2RAD(15.0);
constexpr double kNodeBeyondDetour = 1.5;  // path length / distance, at most
const double kNodeBeyondWayAngle = mrpt::DEG2RAD(30.0);  // with such a path
// From an exit point (it may lie beside a table leg): any free cell near it.
constexpr TLeaveRule kLeaveExit{0.5, 0.0};
constexpr double kFrontierStep = 0.1;  // [m] samples along the exit's way
constexpr int kRetryTrips = 3;         // see planToRetry()
constexpr int kEdgeAmnesties = 3;      // edges given up, tried again
constexpr size_t kTravelWindow = 200;  // path points searched ahead
constexpr size_t kFrontierWindow = 50;
const double kDropCone =
    mrpt::DEG2RAD(60.0);  //
                          // obstacle points kept while accessing
constexpr double kRidgeTolerance = 0.25;  // [m] equidistance to two obstacles
// Rays checking that walls close a dead end: +-80 deg about the way on.
constexpr int kEndSectors = 8;
constexpr double kEndSectorStep = mrpt::DEG2RAD(10.0);
constexpr double kOpenSpaceDistance = 1.5;  // [m] nearest obstacle farther
// A dead end this clear is a room's end seen from its door: looked around at
// before it is recorded (see control()).
constexpr double kLookClearance = 1.5;  // [m]
constexpr double kLookedThrough = 1.0;  // [m] no dead end this near a pass
// [rad] a 180 deg laser has seen all round after half a turn and a bit; a
// room's axis ends (axisJunction()) it sees only facing them: a full turn
const double kLookTurn = M_PI + mrpt::DEG2RAD(20.0);
const double kLookTurnAxis = 2 * M_PI;
constexpr int kLookViews = 5;  // views of a dead end beyond: the GVG goes on
// [m] beyond leave_distance: a dead end nearer is a corner of this one
constexpr double kLookBeyond = 0.5;
// A room's axis (see axisJunction()): its ends seen in this many views of
// the look round, this far [m] from the end looked round at (and at least
// kAxisEndMin from the junction), the way in at least this far off the axis
// [rad].
constexpr double kAxisEndMin = 0.4, kAxisEndMax = 3.0;
// A door off the middle of the long side: the robot goes to the nearer
// end; the axis is then from there to an end seen up to this far [m].
constexpr double kAxisFarEnd = 5.0;
// A junction the look's views show within this [m] of where the way in
// meets the axis is where it is (the way in is curved near the end).
constexpr double kAxisSnap = 0.8;
constexpr double kAxisWayOff = 0.6;   // [m] see axisJunction()
constexpr double kAxisWayInto = 1.0;  // [m] idem
constexpr double kAxisWayIn = 1.5;    // [m] the way in is taken this far out
constexpr int kAxisViews = 3;
const double kAxisAcross = mrpt::DEG2RAD(50.0);
const double kWallSearch = mrpt::DEG2RAD(15.0);  // coarse search range
const double kWallCoarse = mrpt::DEG2RAD(1.0);   // and its step
// A junction driven through this far from all its exits has one more.
const double kNewExitAngle = mrpt::DEG2RAD(55.0);
// A path leaving a node this far from the chosen exit took another one.
const double kOtherExitAngle = mrpt::DEG2RAD(30.0);

constexpr size_t kNotFound = static_cast<size_t>(-1);
// Near returns for the safety layer: kept within this distance [m], one
// per cell of this size [m].
constexpr double kObstacleMemory = 2.0;
constexpr double kObstacleCell = 0.03;
constexpr double kNearReturn = 1.5;         // [m] from the sensor: kept
constexpr double kSeenThroughMargin = 0.1;  // [m] see forgetSeenThrough()
// Escape of a pinned robot (see step()).
constexpr int kEscapeHeadings = 36;
constexpr double kEscapeDistance = 0.2;  // [m] straight move
constexpr double kEscapeGain = 0.02;     // [m] clearance to gain at least
constexpr double kEscapeSpeed = 0.1;     // [m/s]
constexpr double kEscapeTime = 8;        // [s] turn and move, at most
constexpr double kEscapeWindow = 5;      // [s] after one: no other
const double kEscapeAligned = mrpt::DEG2RAD(6.0);
constexpr double kPathLost = 1.0;  // [m] from a known edge's path: left it
constexpr double kPlannedArrival = 0.8;  // [m] see arriveAtPlannedNode()
// [m] a robot given up by the watchdog this near the node it left plans
// again from that node (its odometry wanders ~1 m among chairs).
constexpr double kReplanDistance = 2.5;
// The local GVG's target this far from the path's direction: another branch.
const double kTravelDeviation = mrpt::DEG2RAD(45.0);

/** Index of the first path point outside the circle (centre, radius),
 * searching forwards from `from`, or backwards from the end; npos if none.
 * Where the path crosses a node's exit circle gives the exit it used. */
size_t firstOutside(
    const std::vector<TPoint2D>& path, size_t from, const TPoint2D& centre,
    double radius, bool backwards = false)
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
std::optional<TPoint2D> lastEntry(
    const std::vector<TPoint2D>& path, const TPoint2D& centre, double radius)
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

double bearing(const TPoint2D& from, const TPoint2D& to)
{
	return std::atan2(to.y - from.y, to.x - from.x);
}

/** Type of a node from its exits, relative to the arrival heading. */
laser::TMeetPointType nodeType(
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
		return wrapToPi(n.exits[1].bearing - n.exits[0].bearing) > 0
		           ? T::TurnLeft
		           : T::TurnRight;
	if (degree != 3)
		return T::Unknown;
	// A branch straight on -> the corridor goes on with a branch left or
	// right; none -> the corridor ends on it.
	T t = T::TJunctionEnd;
	for (const auto& e : n.exits)
		if (std::abs(wrapToPi(e.bearing - arrivalHeading)) <
		    mrpt::DEG2RAD(35.0))
			for (const auto& o : n.exits)
			{
				const double rel = wrapToPi(o.bearing - arrivalHeading);
				if (rel > mrpt::DEG2RAD(45.0) && rel < mrpt::DEG2RAD(135.0))
					t = T::TJunctionLeft;
				if (rel < -mrpt::DEG2RAD(45.0) && rel > -mrpt::DEG2RAD(135.0))
					t = T::TJunctionRight;
			}
	return t;
}

struct TLocalGraph
{
	std::vector<TPoint2D> pts;
	std::vector<std::vector<int>> adj;
};

TLocalGraph buildLocalGraph(const TLocalGvg& g)
{
	TLocalGraph lg;
	std::map<std::pair<long, long>, int> index;
	auto id = [&](const TPoint2D& p)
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

constexpr double kCentreTime = 3.0;                 // [s] see step()
constexpr double kCentred = 0.05;                   // [m] idem
constexpr double kShortSpur = 0.3;                  // [m] see gvgTarget()
constexpr double kExitAimReached = 0.3;             // [m] see control()
const double kNeighbourExit = mrpt::DEG2RAD(60.0);  // idem
constexpr double kSpurPenalty = 0.3;                // [rad] see gvgTarget()

// Another exit of `n` within kNeighbourExit of exit k.
bool hasNeighbourExit(const TMeetPoint& n, int k)
{
	for (size_t i = 0; i < n.exits.size(); i++)
		if (static_cast<int>(i) != k &&
		    std::abs(wrapToPi(n.exits[i].bearing - n.exits[k].bearing)) <
		        kNeighbourExit)
			return true;
	return false;
}

double angleOf(const TPoint2D& d)
{
	return std::atan2(d.y, d.x);
}
}  // namespace

std::optional<TPoint2D> gvgTarget(
    const TLocalGvg& gvg, double heading, double length,
    const std::vector<TPoint2D>& stops, TPoint2D* nearest)
{
	const TLocalGraph lg = buildLocalGraph(gvg);
	// Nearest point of the local GVG to the robot (origin).
	double best = std::numeric_limits<double>::infinity();
	int bi = -1, bj = -1;
	TPoint2D q;
	for (size_t i = 0; i < lg.pts.size(); i++)
		for (int j : lg.adj[i])
		{
			if (j < static_cast<int>(i))
				continue;
			const TPoint2D a = lg.pts[i], b = lg.pts[j], d = b - a;
			const double l2 = d.x * d.x + d.y * d.y;
			const double t =
			    l2 > 0 ? std::clamp(-(a.x * d.x + a.y * d.y) / l2, 0.0, 1.0)
			           : 0;
			const TPoint2D p = a + d * t;
			if (p.norm() < best)
			{
				best = p.norm();
				bi = static_cast<int>(i);
				bj = j;
				q = p;
			}
		}
	if (bi < 0)
		return std::nullopt;
	if (nearest)
		*nearest = q;
	auto isStop = [&](const TPoint2D& p)
	{
		for (const auto& s : stops)
			if ((s - p).norm() < 0.25)
				return true;
		return false;
	};
	// Walks `length` from q towards `next` (coming from `from`), choosing at
	// forks the branch nearest to the heading.
	bool leafEnded = false;  // the last walk ended at a leaf, short
	auto walk = [&](int from, int next)
	{
		leafEnded = false;
		TPoint2D cur = q;
		double left = length;
		for (int guard = 0; guard < 10000; guard++)
		{
			const TPoint2D p = lg.pts[next];
			const double seg = (p - cur).norm();
			if (seg >= left)
				return cur + (p - cur) * (left / seg);
			left -= seg;
			cur = p;
			if (isStop(p))
				return p;
			int pick = -1;
			double pickErr = std::numeric_limits<double>::infinity();
			const double along = angleOf(p - lg.pts[from]);
			for (int k : lg.adj[next])
			{
				if (k == from)
					continue;
				const double dir = angleOf(lg.pts[k] - p);
				// Prefer the requested heading; at plain bends just go on.
				const double err = std::abs(wrapToPi(dir - heading)) +
				                   0.3 * std::abs(wrapToPi(dir - along));
				if (err < pickErr)
				{
					pickErr = err;
					pick = k;
				}
			}
			if (pick < 0)
			{
				leafEnded = left > kShortSpur;
				return cur;  // a leaf: the end of the GVG
			}
			from = next;
			next = pick;
		}
		return cur;
	};
	// Both ways along the nearest piece; keep the one leading nearest to
	// the heading (near a fork, the way through the fork may be the right
	// one even if it starts backwards).
	const TPoint2D t1 = walk(bj, bi);
	const bool spur1 = leafEnded;
	const TPoint2D t2 = walk(bi, bj);
	const bool spur2 = leafEnded;
	// The way to the meet-point ahead, when only one way reaches it.
	if (isStop(t1) != isStop(t2))
		return isStop(t1) ? t1 : t2;
	auto err = [&](const TPoint2D& t)
	{
		const TPoint2D d = t - q;
		return d.norm() < 1e-6 ? 10.0
		                       : std::abs(wrapToPi(angleOf(d) - heading));
	};
	// A spur ending well short of the pursuit distance (into the concave
	// corner beside a door post) only if the other way is much worse.
	return err(t1) + (spur1 ? kSpurPenalty : 0) <=
	               err(t2) + (spur2 ? kSpurPenalty : 0)
	           ? t1
	           : t2;
}

CGvgExplorer::CGvgExplorer(const TExplorerOptions& o)
    : m_opts(o),
      m_headingCorrection(o.heading),
      m_scanMatcher(o.scanMatching),
      m_openSpaces(o.openSpaces)
{
}

TGvgGraph CGvgExplorer::graphWithOpenSpaces() const
{
	TGvgGraph g = m_graph;
	m_openSpaces.recordOpenSpaces(g, m_opts.open_space_clearance);
	return g;
}

uint32_t CGvgExplorer::addOrMatchNode(
    const TCandidate& c, const TPose2D& pose, bool& isNew)
{
	// Re-visit: the nearest known node within the gate.
	int best = -1;
	double bestD = m_opts.same_node_distance;
	for (const auto& n : m_graph.nodes)
	{
		const double d =
		    std::hypot(n.pose.x - c.position.x, n.pose.y - c.position.y);
		if (d < bestD && !seenElsewhere({n.pose.x, n.pose.y}, c.position))
		{
			bestD = d;
			best = static_cast<int>(n.id);
		}
	}
	if (best >= 0)
	{
		isNew = false;
		m_graph.nodes[best].visits++;
		return static_cast<uint32_t>(best);
	}
	isNew = true;
	return createNode(c, pose);
}

bool CGvgExplorer::seenElsewhere(
    const TPoint2D& node, const TPoint2D& candidate) const
{
	const double d = (node - candidate).norm();
	if (!m_gvgPose || d < kElsewhereFrom)
		return false;
	const mrpt::poses::CPose2D at(*m_gvgPose);
	for (const auto& m : m_gvg.meetPoints)
		for (const auto& v : m.vertices)
		{
			TPoint2D q;
			at.composePoint(v.x, v.y, q.x, q.y);
			if ((q - candidate).norm() >= kPairMinSeparation &&
			    (q - node).norm() < 0.5 * d)
				return true;
		}
	return false;
}

uint32_t CGvgExplorer::createNode(const TCandidate& c, const TPose2D& pose)
{
	TMeetPoint n;
	n.id = static_cast<uint32_t>(m_graph.nodes.size());
	n.pose = TPose2D(c.position.x, c.position.y, pose.phi);
	n.mapPose = n.pose;
	n.clearance = c.clearance;
	n.degree = static_cast<uint32_t>(c.exits.size());
	for (double b : c.exits)
	{
		TExit e;
		e.bearing = b;
		e.explored = std::find(c.seenExits.begin(), c.seenExits.end(), b) !=
		             c.seenExits.end();
		n.exits.push_back(e);
	}
	n.type = nodeType(n, c.deadEnd, pose.phi, m_opts.open_space_clearance);
	n.observations = 1;
	n.visits = 1;
	n.firstSeen = m_time;
	m_graph.nodes.push_back(n);
	return n.id;
}

int CGvgExplorer::drivenExit(uint32_t node, double bearing)
{
	auto& n = m_graph.nodes[node];
	const int k = nearestExit(n, bearing);
	if (k >= 0 &&
	    (n.exits.size() < 3 ||
	     std::abs(wrapToPi(n.exits[k].bearing - bearing)) < kNewExitAngle))
		return k;
	if (k < 0)
		return k;
	TExit e;
	e.bearing = bearing;
	e.explored = true;
	n.exits.push_back(e);
	n.degree = static_cast<uint32_t>(n.exits.size());
	n.type = nodeType(n, false, n.pose.phi, m_opts.open_space_clearance);
	if (logger)
		logger(
		    "node " + std::to_string(node) + ": new exit " +
		    std::to_string(static_cast<int>(mrpt::RAD2DEG(bearing))));
	return static_cast<int>(n.exits.size()) - 1;
}

void CGvgExplorer::notePair(TCandidate& c, const TCandidate& v) const
{
	const auto& q = v.vertices;
	const bool pair = q.size() == 2 &&
	                  (q[0] - q[1]).norm() >= kPairMinSeparation &&
	                  (q[0] - q[1]).norm() <= m_opts.localGvg.merge_distance;
	if (!pair)
	{
		c.singleViews++;
		return;
	}
	// Each vertex to the running mean it continues.
	const bool swap = c.pairViews > 0 &&
	                  (q[0] - c.pairA).norm() + (q[1] - c.pairB).norm() >
	                      (q[0] - c.pairB).norm() + (q[1] - c.pairA).norm();
	const TPoint2D a = swap ? q[1] : q[0], b = swap ? q[0] : q[1];
	c.pairViews++;
	if (c.pairViews == 1)
	{
		c.pairA = a;
		c.pairB = b;
		return;
	}
	c.pairA = c.pairA + (a - c.pairA) * (1.0 / c.pairViews);
	c.pairB = c.pairB + (b - c.pairB) * (1.0 / c.pairViews);
}

std::optional<std::pair<CGvgExplorer::TCandidate, CGvgExplorer::TCandidate>>
CGvgExplorer::splitPair(const TCandidate& c, const TPose2D& pose) const
{
	if (c.deadEnd || c.pairViews < kPairViews || c.pairViews < c.singleViews)
		return std::nullopt;
	const TPoint2D here(pose.x, pose.y);
	const bool aNearer = (c.pairA - here).norm() <= (c.pairB - here).norm();
	TCandidate near = c, far = c;
	near.position = aNearer ? c.pairA : c.pairB;
	far.position = aNearer ? c.pairB : c.pairA;
	for (auto* side : {&near, &far})
	{
		side->exits.clear();
		side->seenExits.clear();
	}
	// Each exit to the junction nearer to where it crosses the exit circle.
	for (double b : c.exits)
	{
		double nb;
		auto& side = exitJunction(
		                 c.position, b, m_opts.exit_circle_radius,
		                 near.position, far.position, nb) == 0
		                 ? near
		                 : far;
		side.exits.push_back(nb);
		if (std::find(c.seenExits.begin(), c.seenExits.end(), b) !=
		    c.seenExits.end())
			side.seenExits.push_back(nb);
	}
	// Two T junctions: two exits each besides the way between them.
	if (near.exits.size() < 2 || far.exits.size() < 2)
		return std::nullopt;
	near.exits.push_back(bearing(near.position, far.position));
	far.exits.push_back(bearing(far.position, near.position));
	return std::make_pair(near, far);
}

void CGvgExplorer::addPartner(
    uint32_t id, const TCandidate& partner, const TPoint2D& offset,
    double frameDelta, const TPose2D& pose)
{
	const double cd = std::cos(frameDelta), sd = std::sin(frameDelta);
	const TPoint2D a(m_graph.nodes[id].pose.x, m_graph.nodes[id].pose.y);
	const TPoint2D at =
	    a +
	    TPoint2D(cd * offset.x - sd * offset.y, sd * offset.x + cd * offset.y);
	// Known: a node nearer to it than to `id` (seen as a pair before).
	int best = -1;
	double bestD = m_opts.same_node_distance;
	for (const auto& n : m_graph.nodes)
	{
		const TPoint2D p(n.pose.x, n.pose.y);
		if (n.id != id && (p - at).norm() < bestD &&
		    (p - at).norm() < (p - a).norm())
		{
			bestD = (p - at).norm();
			best = static_cast<int>(n.id);
		}
	}
	uint32_t pid;
	if (best >= 0)
	{
		pid = static_cast<uint32_t>(best);
		m_graph.nodes[pid].visits++;
	}
	else
	{
		TCandidate q = partner;
		q.position = at;
		for (auto* list : {&q.exits, &q.seenExits})
			for (double& b : *list)
				b = wrapToPi(b + frameDelta);
		pid = createNode(q, TPose2D(pose.x, pose.y, pose.phi + frameDelta));
		auto walls = m_walls;
		for (auto& [dir, len] : walls)
			dir = laser::wrapHalfPi(dir + frameDelta);
		m_nodeWalls[pid] = walls;
	}
	for (const auto& e : m_graph.edges)
		if ((e.from == id && e.to == pid) || (e.from == pid && e.to == id))
			return;
	const TPoint2D b(m_graph.nodes[pid].pose.x, m_graph.nodes[pid].pose.y);
	const int ka = drivenExit(id, bearing(a, b));
	const int kb = drivenExit(pid, bearing(b, a));
	if (ka < 0 || kb < 0)
		return;
	const auto& f = m_graph.nodes[id].pose;
	TGvgEdge e;
	e.id = static_cast<uint32_t>(m_graph.edges.size());
	e.from = id;
	e.to = pid;
	e.length = (b - a).norm();
	e.polyline = {
	    {0, 0},
	    {std::cos(f.phi) * (b.x - a.x) + std::sin(f.phi) * (b.y - a.y),
	     -std::sin(f.phi) * (b.x - a.x) + std::cos(f.phi) * (b.y - a.y)}};
	// Both ends seen in the same views: as certain as a node's position.
	e.relPose.mean =
	    mrpt::poses::CPose2D(m_graph.nodes[pid].pose - m_graph.nodes[id].pose);
	e.relPose.cov.setZero();
	e.relPose.cov(0, 0) = e.relPose.cov(1, 1) = 0.05 * 0.05;
	e.relPose.cov(2, 2) = mrpt::DEG2RAD(0.5) * mrpt::DEG2RAD(0.5);
	m_graph.edges.push_back(e);
	for (const auto& [n, k] : {std::pair{id, ka}, {pid, kb}})
	{
		m_graph.nodes[n].exits[k].edge = e.id;
		m_graph.nodes[n].exits[k].explored = true;
	}
	if (logger)
		logger(
		    "offset pair: node " + std::to_string(pid) + " at (" +
		    std::to_string(b.x) + ", " + std::to_string(b.y) +
		    ") joined to node " + std::to_string(id));
}

void CGvgExplorer::leaveThrough(uint32_t node, int exit)
{
	auto& n = m_graph.nodes[node];
	m_prevNode = static_cast<int>(node);
	m_prevExit = exit;
	if (exit >= 0)
	{
		n.exits[exit].explored = true;
		m_heading = n.exits[exit].bearing;
		m_headingSet = true;
		m_turning = true;
	}
	m_lastNodePos = TPoint2D(n.pose.x, n.pose.y);
	m_wentAway = false;
	endLook();
	m_travelled = 0;
	m_edgePath.clear();
}

void CGvgExplorer::voteBranches(
    TCandidate& c, const TLocalGvg& L, const TPose2D& pose) const
{
	const double cs = std::cos(pose.phi), sn = std::sin(pose.phi);
	const double dx = c.position.x - pose.x, dy = c.position.y - pose.y;
	const TPoint2D centre(
	    cs * dx + sn * dy, -sn * dx + cs * dy);  // robot frame
	const double R = m_opts.exit_circle_radius;
	std::vector<double> found;
	for (const auto& [a, b] : L.edges)
	{
		const double da = (a - centre).norm(), db = (b - centre).norm();
		if (std::abs(db - da) < 1e-9)
			continue;
		if ((da < R) == (db < R))
			continue;
		// The crossing point, by interpolation on the piece.
		const double t = (R - da) / (db - da);
		const TPoint2D p = a + (b - a) * t;
		const double bearing =
		    wrapToPi(std::atan2(p.y - centre.y, p.x - centre.x) + pose.phi);
		bool dup = false;
		for (double f : found)
			dup |= std::abs(wrapToPi(f - bearing)) < 0.4;
		if (!dup)
			found.push_back(bearing);
	}
	for (double f : found)
	{
		bool merged = false;
		for (auto& [b, n] : c.branchVotes)
			if (std::abs(wrapToPi(b - f)) < 0.4)
			{
				b = wrapToPi(b + wrapToPi(f - b) / (n + 1));
				n++;
				merged = true;
				break;
			}
		if (!merged)
			c.branchVotes.push_back({f, 1});
	}
}

bool CGvgExplorer::enclosedDeadEnd(
    const TPoint2D& at, double clearance, double exitBearing) const
{
	// Walls must close the half beyond the end: a way seen open there (a
	// GVG fragment of a partial view, beside a column) is no dead end.
	const double reach = 1.5 * clearance + 0.3;
	for (int k = -kEndSectors; k <= kEndSectors; k++)
	{
		const double b = exitBearing + M_PI + k * kEndSectorStep;
		if (m_openSpaces.seenFreeRay(at, b, 0.5 * clearance, reach))
			return false;
	}
	return true;
}

double CGvgExplorer::arrivalBearing(
    const TPoint2D& at, const TPose2D& pose) const
{
	const size_t kIn =
	    firstOutside(m_edgePath, 0, at, m_opts.exit_circle_radius, true);
	return kIn != kNotFound ? bearing(at, m_edgePath[kIn])
	                        : wrapToPi(pose.phi + M_PI);
}

std::vector<double> CGvgExplorer::exitsOf(
    const TCandidate& c, const TPose2D& pose) const
{
	// Where the path crossed the exit circle: the heading misleads when the
	// pursuit has begun to round the node before arriving.
	const double back = arrivalBearing(c.position, pose);
	std::vector<double> exits;
	// A branch is an exit when seen in several views, and in a fair share
	// of them (one odd view must not add an exit).
	int most = 0;
	for (const auto& bv : c.branchVotes)
		most = std::max(most, bv.second);
	// Strongest first; a weaker cluster beside a kept one (the running
	// means of one branch's votes drift apart) is the same branch.
	auto votes = c.branchVotes;
	std::sort(
	    votes.begin(), votes.end(),
	    [](const auto& a, const auto& b) { return a.second > b.second; });
	if (!c.deadEnd)
		for (const auto& [b, n] : votes)
		{
			bool same = false;
			for (double e : exits)
				same |= std::abs(wrapToPi(e - b)) < kSameExitAngle;
			if (n >= 2 && n >= 0.25 * most && !same)
				exits.push_back(b);
		}
	// The way we came is an exit even when it was never in view.
	bool hasBack = false;
	for (double e : exits)
		hasBack |= std::abs(wrapToPi(e - back)) < kSameExitAngle;
	if (!hasBack)
		exits.push_back(back);
	return exits;
}

double CGvgExplorer::refineHeading(
    uint32_t node, double delta, double range) const
{
	const auto it = m_nodeWalls.find(node);
	if (it == m_nodeWalls.end())
		return delta;
	const double guess = delta;
	// Coarse: the rotation within +-range of the guess that lines up the
	// most wall length (spinning in place in a hall can cost 10 deg).
	auto alignedLength = [&](double d)
	{
		double total = 0;
		for (const auto& [a, la] : m_walls)
			for (const auto& [b, lb] : it->second)
				if (std::abs(laser::wrapHalfPi(b - (a + d))) < kWallCoarse)
					total += std::min(la, lb);
		return total;
	};
	double bestDelta = delta, bestLength = alignedLength(delta);
	for (double d = -range; d <= range; d += kWallCoarse)
	{
		const double l = alignedLength(delta + d);
		if (l > bestLength + 1e-9)
		{
			bestLength = l;
			bestDelta = delta + d;
		}
	}
	if (bestLength < kMinWallWeight)
		return delta;
	delta = bestDelta;
	// Fine: two rounds of matching each wall now to the nearest stored
	// direction (within kWallMatch), length-weighted mean.
	for (int round = 0; round < 2; round++)
	{
		double sum = 0, weight = 0;
		for (const auto& [a, la] : m_walls)
		{
			double best = kWallMatch, bestL = 0;
			for (const auto& [b, lb] : it->second)
			{
				const double d = laser::wrapHalfPi(b - (a + delta));
				if (std::abs(d) < std::abs(best))
				{
					best = d;
					bestL = lb;
				}
			}
			if (bestL > 0)
			{
				const double w = std::min(la, bestL);
				sum += w * best;
				weight += w;
			}
		}
		if (weight < kMinWallWeight)
			break;
		delta += sum / weight;
	}
	return std::clamp(delta, guess - range, guess + range);
}

void CGvgExplorer::arrive(
    const TCandidate& c, const TPose2D& pose, const TCandidate* partner)
{
	m_noveltyTime = m_time;  // a node reached: progress
	bool isNew = false;
	const uint32_t id = addOrMatchNode(c, pose, isNew);
	if (m_plannedEdge >= 0 && m_prevNode >= 0)
	{
		// Travelling a known edge and not at its far node: the robot could
		// not follow it (clutter, a branch it cannot tell apart). Twice, and
		// the planner gives it up instead of sending the robot round again.
		const auto& pe = m_graph.edges[m_plannedEdge];
		const uint32_t expected =
		    pe.from == static_cast<uint32_t>(m_prevNode) ? pe.to : pe.from;
		if (id != expected && ++m_edgeFailures[m_plannedEdge] >= 2)
		{
			m_avoidEdges.insert(static_cast<uint32_t>(m_plannedEdge));
			if (logger)
				logger(
				    "edge " + std::to_string(m_plannedEdge) +
				    " not followed twice: avoided");
		}
	}
	m_plannedEdge = -1;
	auto& node = m_graph.nodes[id];
	// The node as measured on arrival, in the frame the robot left the
	// previous node in: with the edge, what the layout optimisation uses.
	TPose2D observed = node.pose;
	double frameDelta = 0;  // current odometry frame -> node's stored frame
	if (isNew)
		m_nodeWalls[id] = m_walls;
	if (!isNew)
	{
		// Back on a known node: where the map says it is, and the bearings
		// of its exits, win over the drifted odometry from now on.
		double sum = 0;
		int n = 0;
		for (double b : c.exits)
		{
			const int k = nearestExit(node, b);
			const double d = wrapToPi(node.exits[k].bearing - b);
			if (std::abs(d) < 0.3)
			{
				sum += d;
				n++;
			}
		}
		// How far the heading can be off the node's frame: not at all with
		// the building's axis (the Manhattan option: no error adds up), else
		// the drift since the last fix. A wider search lines up the wrong
		// walls (ragged ones, angled cupboards) by chance.
		const double sOdoHeading =
		    m_headingCorrection.absoluteHeadingSigma().value_or(mrpt::DEG2RAD(
		        0.1 + m_opts.odometry_heading_drift_deg * m_sinceFix));
		const double sNodeHeading =
		    mrpt::DEG2RAD(m_opts.node_heading_sigma_deg);
		const double range = std::clamp(
		    3 * std::hypot(sOdoHeading, sNodeHeading), kWallCoarse,
		    kWallSearch);
		const double delta = refineHeading(
		    id, std::clamp(n >= 2 ? sum / n : 0.0, -range, range), range);
		frameDelta = delta;
		const double cd = std::cos(delta), sd = std::sin(delta);
		const TPose2D fullFix(
		    node.pose.x - (cd * c.position.x - sd * c.position.y),
		    node.pose.y - (sd * c.position.x + cd * c.position.y), delta);
		observed =
		    (mrpt::poses::CPose2D() - mrpt::poses::CPose2D(fullFix)).asTPose() +
		    node.pose;
		// Both the node as seen again (its position to ~0.2 m, its heading
		// from the walls to a fraction of a degree) and the odometry (its
		// heading corrected with the walls: it drifts slowly) are
		// uncertain: each correction weighed against the drift since the
		// last one.
		auto gain = [](double sOdo, double sNode)
		{ return sOdo * sOdo / (sOdo * sOdo + sNode * sNode); };
		const double k = gain(
		    0.02 + m_opts.odometry_drift * m_sinceFix,
		    m_opts.node_position_sigma);
		const double kh = gain(sOdoHeading, sNodeHeading);
		const double dh = delta * kh;
		const double ch = std::cos(dh), sh = std::sin(dh);
		const TPoint2D target =
		    c.position + (TPoint2D(node.pose.x, node.pose.y) - c.position) * k;
		const TPose2D fix(
		    target.x - (ch * c.position.x - sh * c.position.y),
		    target.y - (sh * c.position.x + ch * c.position.y), dh);
		m_correction = fix + m_correction;
		m_sinceFix = 0;
		m_gvgPose.reset();  // its pose is in the old frame: recompute
	}
	// The exit we came through points to where the path crossed the exit
	// circle (the arrival heading misleads after a curved approach in an
	// open space); in the node's stored frame.
	const int in =
	    drivenExit(id, arrivalBearing(c.position, pose) + frameDelta);
	if (m_prevNode >= 0 && m_prevExit >= 0)
	{
		// The exit actually driven out of: where the path left the
		// previous node's exit circle (a blocked robot may have turned to
		// another branch). The chosen one, if not driven, stays to explore.
		auto& prev = m_graph.nodes[m_prevNode];
		const TPoint2D pp(prev.pose.x, prev.pose.y);
		const size_t kOut =
		    firstOutside(m_edgePath, 0, pp, m_opts.exit_circle_radius);
		if (kOut != kNotFound)
		{
			// Another exit is nearer to where the path left, and the chosen
			// one clearly not it (two exits may be only ~45 deg apart).
			const double left = bearing(pp, m_edgePath[kOut]);
			const int actual = drivenExit(m_prevNode, left);
			if (actual >= 0 && actual != m_prevExit &&
			    std::abs(wrapToPi(left - prev.exits[m_prevExit].bearing)) >
			        kOtherExitAngle)
			{
				// Twice, and the exit is given up: the robot cannot take it
				// (it would go round forever).
				// It stays unexplored in the map (the run is not complete).
				const bool giveUp =
				    ++m_exitFailures[{m_prevNode, m_prevExit}] >= 2;
				if (giveUp)
					m_avoidExits.insert(
					    {static_cast<uint32_t>(m_prevNode), m_prevExit});
				if (prev.exits[m_prevExit].edge < 0)
					prev.exits[m_prevExit].explored = false;
				prev.exits[actual].explored = true;
				if (logger)
					logger(
					    "left node " + std::to_string(m_prevNode) +
					    " by another exit than chosen" +
					    (giveUp ? " twice: exit given up" : ""));
				m_prevExit = actual;
			}
		}
	}
	if (m_prevNode == static_cast<int>(id) && in >= 0 && in == m_prevExit)
	{
		// Came back the way it left, having reached nothing: that exit's
		// branch ends with no meet-point (a spur into a corner).
		node.exits[in].explored = true;
		if (logger)
			logger(
			    "back at node " + std::to_string(id) +
			    " through the exit it left by: a spur");
	}
	else if (m_prevNode >= 0 && in >= 0 && !(m_frontierTrip && !isNew))
	{
		// A new edge unless we came back along a known one.
		const bool known = node.exits[in].edge >= 0 && m_prevExit >= 0 &&
		                   m_graph.nodes[m_prevNode].exits[m_prevExit].edge ==
		                       node.exits[in].edge;
		if (!known)
		{
			// Left through an exit that already had an edge: the robot drove
			// that edge to its far node without recognising it (a missed
			// arrival) and went on; the new edge starts there.
			int fromNode = m_prevNode, fromExit = m_prevExit;
			size_t pathStart = 0;
			double skipped = 0;
			const int old =
			    m_prevExit >= 0
			        ? m_graph.nodes[m_prevNode].exits[m_prevExit].edge
			        : -1;
			if (old >= 0)
			{
				const auto& oe = m_graph.edges[old];
				const int far = static_cast<int>(
				    oe.from == static_cast<uint32_t>(m_prevNode) ? oe.to
				                                                 : oe.from);
				const TPoint2D fp(
				    m_graph.nodes[far].pose.x, m_graph.nodes[far].pose.y);
				size_t best = 0;
				double bd = std::numeric_limits<double>::infinity();
				for (size_t k = 0; k < m_edgePath.size(); k++)
					if ((m_edgePath[k] - fp).norm() < bd)
					{
						bd = (m_edgePath[k] - fp).norm();
						best = k;
					}
				const size_t out = firstOutside(
				    m_edgePath, best, fp, m_opts.exit_circle_radius);
				if (far != static_cast<int>(id) && far != m_prevNode &&
				    bd < m_opts.same_node_distance && out != kNotFound)
				{
					fromNode = far;
					fromExit = drivenExit(far, bearing(fp, m_edgePath[out]));
					pathStart = best;
					for (size_t k = 1; k <= best; k++)
						skipped += (m_edgePath[k] - m_edgePath[k - 1]).norm();
					if (logger)
						logger(
						    "passed node " + std::to_string(far) +
						    " unseen: edge from there");
				}
			}
			TGvgEdge e;
			e.id = static_cast<uint32_t>(m_graph.edges.size());
			e.from = static_cast<uint32_t>(fromNode);
			e.to = id;
			e.length = std::max(0.0, m_travelled - skipped);
			const auto& f = m_graph.nodes[fromNode].pose;
			for (size_t k = pathStart; k < m_edgePath.size(); k++)
			{
				// polyline in the from-node frame
				const double dx = m_edgePath[k].x - f.x,
				             dy = m_edgePath[k].y - f.y;
				e.polyline.push_back(
				    {std::cos(f.phi) * dx + std::sin(f.phi) * dy,
				     -std::sin(f.phi) * dx + std::cos(f.phi) * dy});
			}
			// Odometry-like uncertainty growing with the length driven.
			e.relPose.mean = mrpt::poses::CPose2D(observed - f);
			const double sxy = 0.05 + 0.02 * e.length;
			// Its heading: with the building's axis both ends' headings are
			// absolute (a fraction of a degree); else it drifts with length.
			const auto absolute = m_headingCorrection.absoluteHeadingSigma();
			const double syaw =
			    absolute
			        ? std::sqrt(2.0) * std::max(*absolute, mrpt::DEG2RAD(0.2))
			        : mrpt::DEG2RAD(0.5 + 0.3 * e.length);
			e.relPose.cov.setZero();
			e.relPose.cov(0, 0) = e.relPose.cov(1, 1) = sxy * sxy;
			e.relPose.cov(2, 2) = syaw * syaw;
			m_graph.edges.push_back(e);
			if (fromExit >= 0)
			{
				m_graph.nodes[fromNode].exits[fromExit].edge = e.id;
				m_graph.nodes[fromNode].exits[fromExit].explored = true;
			}
			node.exits[in].edge = e.id;
		}
		node.exits[in].explored = true;
	}
	if (partner)  // may reallocate the nodes: `node` is not used below
		addPartner(
		    id, *partner, partner->position - c.position, frameDelta, pose);
	m_frontierTrip = false;
	// Next: an unexplored exit here, or the nearest node with one.
	auto plan = planNextExit(m_graph, id, m_avoidEdges, m_avoidExits);
	if (logger)
	{
		std::string ex;
		const auto& arrived = m_graph.nodes[id];
		for (const auto& e : arrived.exits)
			ex += " " +
			      std::to_string(static_cast<int>(mrpt::RAD2DEG(e.bearing))) +
			      (e.explored ? "x" : "o");
		logger(
		    "t=" + std::to_string(static_cast<int>(m_time)) + " arrive " +
		    (isNew ? "new " : "known ") + std::to_string(id) + " at (" +
		    std::to_string(arrived.pose.x) + ", " +
		    std::to_string(arrived.pose.y) + ") from " +
		    std::to_string(m_prevNode) + " exits" + ex + " -> " +
		    (plan ? "goal " + std::to_string(plan->goal) + " hops " +
		                std::to_string(plan->path.size())
		          : std::string("done")));
	}
	if (!plan)
	{
		leaveThrough(id, -1);
		if (startFrontierTravel(pose) || startExitRetry(pose))
			return;
		plan = planToRetry(id);
		if (!plan && m_edgeAmnesties < kEdgeAmnesties)
		{
			// The only ways on are edges given up (out of a dead end whose
			// edge the watchdog gave up): one of them once more.
			plan = planNextExit(m_graph, id, {}, m_avoidExits);
			if (plan)
			{
				m_edgeAmnesties++;
				if (logger)
					logger("only edges given up lead on: one tried again");
			}
		}
		if (!plan)
		{
			// Exits left and no way to them, or no frontier: maybe a pocket
			// of clutter (see checkProgress()), or a room whose door leaves
			// less clearance in the grid than the robot had coming in
			// (Freiburg 079 seed 5 ended in one with two rooms unseen).
			// Last, back the way the robot came (furniture seed 3 ended in
			// the north-west room with a quarter of the floor unseen).
			if (!startExitReturn(pose) &&
			    !startExitReturn(pose, kLeavePocket) &&
			    !startFrontierTravel(pose, kLeavePocket) &&
			    !startFrontierTravel(
			        pose,
			        {kLeavePocket.radius, kLeavePocket.clearance, &m_path}))
				stop();
			return;
		}
		if (logger)
			logger(
			    "exit " + std::to_string(plan->goalExit) + " of node " +
			    std::to_string(plan->goal) +
			    " to be tried again: going there over the graph");
	}
	const int out =
	    plan->path.empty() ? plan->goalExit : plan->path.front().second;
	leaveThrough(id, out);
	m_plannedEdge =
	    plan->edges.empty() ? -1 : static_cast<int>(plan->edges.front());
	// A known edge is driven along its recorded path (the GVG alone may
	// lead elsewhere at a junction the robot never recognised).
	m_travelPath.clear();
	m_travelIndex = 0;
	if (m_plannedEdge >= 0)
	{
		const auto& e = m_graph.edges[m_plannedEdge];
		const auto& f = m_graph.nodes[e.from].pose;
		const double c = std::cos(f.phi), s = std::sin(f.phi);
		for (const auto& q : e.polyline)
			m_travelPath.emplace_back(
			    f.x + c * q.x - s * q.y, f.y + s * q.x + c * q.y);
		if (e.from != id)
			std::reverse(m_travelPath.begin(), m_travelPath.end());
	}
}

namespace
{
struct TPathPursuit
{
	size_t nearest = 0;  //!< path point nearest to the robot
	double distance = std::numeric_limits<double>::infinity();  //!< to it
	size_t target = 0;  //!< the point `lookahead` beyond it
	double ahead = 0;   //!< path length from nearest to target [m]
};

// Searched forwards from `from`, within `window` points (a path may pass
// the same place twice).
TPathPursuit pursuePath(
    const std::vector<TPoint2D>& path, size_t from, size_t window,
    const TPoint2D& here, double lookahead)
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
}  // namespace

namespace
{
/** Adds a view of `p` to the clusters of views within `radius`. */
void addView(
    std::vector<std::pair<TPoint2D, int>>& clusters, const TPoint2D& p,
    double radius)
{
	for (auto& [q, n] : clusters)
		if ((q - p).norm() < radius)
		{
			q = q + (p - q) * (1.0 / ++n);
			return;
		}
	clusters.push_back({p, 1});
}
}  // namespace

void CGvgExplorer::lookStep(
    const TLocalGvg& L, bool fresh, const TPose2D& pose, double& v, double& w)
{
	v = 0;
	TCandidate& c = *m_look;
	if (m_lookLastPhi)
		m_lookTurned += std::abs(wrapToPi(pose.phi - *m_lookLastPhi));
	m_lookLastPhi = pose.phi;
	if (fresh)
	{
		// Dead ends beyond this one, seen from here (a pocket behind a door
		// leaf): views of the same place, clustered. None back along the way
		// in (the far end of a long room, past the junction the robot came
		// through), none where a look went on already.
		const double back = arrivalBearing(c.position, pose);
		const double cs = std::cos(pose.phi), sn = std::sin(pose.phi);
		auto toWorld = [&](const TPoint2D& p)
		{
			return TPoint2D(
			    pose.x + cs * p.x - sn * p.y, pose.y + sn * p.x + cs * p.y);
		};
		for (const auto& m : L.deadEnds)
		{
			const TPoint2D pw = toWorld(m.position);
			const double d = (pw - c.position).norm();
			// The ends of a room's axis, perhaps (axisJunction()).
			if (!lookedThrough(pw) && d >= kAxisEndMin && d < kAxisFarEnd &&
			    enclosedDeadEnd(
			        pw, m.clearance, m.exitBearings.front() + pose.phi))
				addView(m_lookAxisEnds, pw, m_opts.track_distance);
			if (lookedThrough(pw) || d < m_opts.leave_distance + kLookBeyond ||
			    std::abs(wrapToPi(bearing(c.position, pw) - back)) <
			        kSameExitAngle ||
			    !enclosedDeadEnd(
			        pw, m.clearance, m.exitBearings.front() + pose.phi))
				continue;
			addView(m_lookDeadEnds, pw, m_opts.track_distance);
		}
		for (const auto& m : L.meetPoints)
		{
			const TPoint2D pw = toWorld(m.position);
			const double d = (pw - c.position).norm();
			if (d >= kAxisEndMin && d < kAxisFarEnd)
				addView(m_lookJunctions, pw, m_opts.track_distance);
		}
	}
	// One end of a room's axis seen and not yet the other: on round, the
	// other lies on the side not faced yet.
	const bool axisEnd =
	    m_prevNode >= 0 &&
	    std::any_of(
	        m_lookAxisEnds.begin(), m_lookAxisEnds.end(),
	        [&](const auto& end)
	        {
		        return end.second >= kAxisViews &&
		               (end.first - c.position).norm() < kAxisEndMax;
	        });
	const double turn =
	    axisEnd && !axisJunction(c, pose) ? kLookTurnAxis : kLookTurn;
	if (m_lookTurned < turn)
	{
		w = m_opts.max_w;
		return;
	}
	w = 0;
	TCandidate node = *m_look;
	m_look.reset();
	std::vector<TPoint2D> ends;  // seen in enough views
	for (const auto& [q, n] : m_lookDeadEnds)
		if (n >= kLookViews)
			ends.push_back(q);
	m_lookDeadEnds.clear();
	if (logger)
	{
		std::string seen;
		for (const auto& q : ends)
			seen +=
			    " (" + std::to_string(q.x) + ", " + std::to_string(q.y) + ")";
		std::string axis;
		for (const auto* list : {&m_lookAxisEnds, &m_lookJunctions})
		{
			axis += list == &m_lookAxisEnds ? "; axis ends" : "; junctions";
			for (const auto& [q, n] : *list)
				axis += " (" + std::to_string(q.x) + ", " +
				        std::to_string(q.y) + ") x" + std::to_string(n);
		}
		logger(
		    "looked round at (" + std::to_string(node.position.x) + ", " +
		    std::to_string(node.position.y) + "): " +
		    (seen.empty() ? std::string("a dead end")
		                  : "dead ends beyond at" + seen) +
		    axis);
	}
	const auto axis = axisJunction(node, pose);
	if (ends.size() == 1 && !axis)
	{
		// No node here: the GVG goes on (round a door leaf) to that end.
		m_lookedThrough.push_back(node.position);
		m_passedThrough = true;
		m_heading = bearing({pose.x, pose.y}, ends.front());
		m_headingSet = true;
		m_turning = true;
		return;
	}
	// None, or two or more (a room's ends): this one is an end too, unless
	// the way in meets the axis of the room between two ends.
	if (axis)
	{
		node = *axis;
		if (logger)
			logger(
			    "the way in meets a room's axis at (" +
			    std::to_string(node.position.x) + ", " +
			    std::to_string(node.position.y) + "): a junction");
	}
	else
		node.exits = exitsOf(node, pose);
	m_lookAxisEnds.clear();
	m_lookJunctions.clear();
	m_mode = "follow";
	arrive(node, pose);
}

std::optional<CGvgExplorer::TCandidate> CGvgExplorer::axisJunction(
    const TCandidate& end, const TPose2D& pose) const
{
	// A room entered from its long side: its GVG comes in from the door to
	// the room's axis and goes along the axis both ways, to an end each.
	// Seen from the door, the far wall makes this look like an end; the
	// 180 deg laser sees the axis's ends only from inside, turning round.
	// The junction is where the way in meets the axis: the way in (where
	// the path crossed kAxisWayIn around the end) projected on the line
	// through the two ends, between them, the way in across it. Its two
	// branches along the axis were seen whole in the look, to their ends:
	// explored. Not at the start: no way in.
	if (m_prevNode < 0)
		return std::nullopt;
	const double back = arrivalBearing(end.position, pose);
	// Where the path came in: the robot's approach bends towards the end,
	// the way in nearer the door is straighter.
	const size_t kIn =
	    firstOutside(m_edgePath, 0, end.position, kAxisWayIn, true);
	const TPoint2D wayIn =
	    kIn != kNotFound
	        ? m_edgePath[kIn]
	        : end.position +
	              TPoint2D(std::cos(back), std::sin(back)) * kAxisWayIn;
	// Pairs of axis ends either side of `end`, each within kAxisEndMax; or
	// `end` itself and one up to kAxisFarEnd (the door is nearer that end).
	// The latter only with the junction seen on the axis (else the pocket
	// behind a door leaf, seen beyond the end, would make one).
	std::vector<std::pair<TPoint2D, TPoint2D>> axes;
	for (size_t a = 0; a < m_lookAxisEnds.size(); a++)
	{
		const auto& [A, na] = m_lookAxisEnds[a];
		if (na < kAxisViews)
			continue;
		axes.emplace_back(end.position, A);
		if ((A - end.position).norm() >= kAxisEndMax)
			continue;
		for (size_t b = a + 1; b < m_lookAxisEnds.size(); b++)
		{
			const auto& [B, nb] = m_lookAxisEnds[b];
			if (nb >= kAxisViews && (B - end.position).norm() < kAxisEndMax)
				axes.emplace_back(A, B);
		}
	}
	std::optional<TCandidate> best;
	double bestLength = 0;
	for (const auto& [A, B] : axes)
	{
		const double length = (B - A).norm();
		if (length <= bestLength)
			continue;
		const TPoint2D u = (B - A) * (1.0 / length);
		const TPoint2D e = end.position - A, w = wayIn - A;
		const double along = w.x * u.x + w.y * u.y;
		const double across = std::abs(e.x * u.y - e.y * u.x);
		const double axis = std::atan2(u.y, u.x);
		// The way in comes across the axis: the last metre of the approach
		// does, or (it slid down the axis to the end) the way farther out
		// lies well off the axis.
		bool wayAcross =
		    std::abs(std::sin(back - axis)) >= std::sin(kAxisAcross) ||
		    std::abs(w.x * u.y - w.y * u.x) >= kAxisWayOff;
		if (along < kAxisEndMin || along > length - kAxisEndMin ||
		    across > m_opts.leave_distance + kLookBeyond)
			continue;
		// A junction seen on the axis near there is the place.
		double snap = kAxisSnap;
		std::optional<TPoint2D> seenThere;
		for (const auto& [q, n] : m_lookJunctions)
		{
			const TPoint2D r = q - A;
			const double qa = r.x * u.x + r.y * u.y;
			const double qd = (q - (A + u * along)).norm();
			if (n >= kAxisViews && qd < snap &&
			    std::abs(r.x * u.y - r.y * u.x) < m_opts.track_distance &&
			    qa >= kAxisEndMin && qa <= length - kAxisEndMin)
			{
				snap = qd;
				seenThere = q;
			}
		}
		if (!seenThere && A == end.position)
			continue;
		// Or it came into the junction seen on the axis from across it.
		if (seenThere && !wayAcross)
			if (const auto into =
			        lastEntry(m_edgePath, *seenThere, kAxisWayInto))
				wayAcross =
				    std::abs(std::sin(bearing(*seenThere, *into) - axis)) >=
				    std::sin(kAxisAcross);
		if (!wayAcross)
			continue;
		TCandidate j = end;
		j.position = seenThere.value_or(A + u * along);
		j.deadEnd = false;
		j.seenExits = {bearing(j.position, A), bearing(j.position, B)};
		j.exits = j.seenExits;
		j.exits.push_back(arrivalBearing(j.position, pose));
		bestLength = length;
		best = j;
	}
	return best;
}

void CGvgExplorer::checkProgress(const TPose2D& pose)
{
	const TPoint2D here(pose.x, pose.y);
	// A trip over the seen space has its own time limit; the first step
	// starts the clock.
	if (m_mode == "frontier" || m_path.size() <= 1)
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
	if (m_mode == "frontier" ||
	    (!wandering && m_time - m_progressTime < kStuckTime))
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
					n.degree = static_cast<uint32_t>(n.exits.size());
					n.type = nodeType(
					    n, n.type == laser::TMeetPointType::DeadEnd, n.pose.phi,
					    m_opts.open_space_clearance);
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
	// branch, and nothing unseen beyond it.
	for (auto& n : m_graph.nodes)
		for (size_t k = 0; k < n.exits.size(); k++)
		{
			if (n.exits[k].explored)
				continue;
			const auto to = nodeBeyond(n.id, static_cast<int>(k));
			if (!to)
				continue;
			n.exits[k].explored = true;
			if (logger)
				logger(
				    "node " + std::to_string(n.id) + ": exit " +
				    std::to_string(
				        static_cast<int>(mrpt::RAD2DEG(n.exits[k].bearing))) +
				    " leads to node " + std::to_string(*to) +
				    " in seen space: explored");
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
		n.degree = static_cast<uint32_t>(n.exits.size());
		n.type = nodeType(
		    n, n.type == laser::TMeetPointType::DeadEnd, n.pose.phi,
		    m_opts.open_space_clearance);
	}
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

double safeSpeed(
    const std::vector<TPoint2D>& obstacles, double v, double w,
    double robotRadius)
{
	const double R = robotRadius + 0.03;
	// Along the arc the command describes, the first footprint position
	// that comes nearer than R to an obstacle it is approaching.
	const double k = v > 1e-3 ? w / v : 0;
	for (double len = 0.02; len <= 1.0; len += 0.02)
	{
		const TPoint2D c =
		    std::abs(k) < 1e-6
		        ? TPoint2D(len, 0)
		        : TPoint2D(std::sin(k * len) / k, (1 - std::cos(k * len)) / k);
		for (const auto& p : obstacles)
		{
			const double d = (p - c).norm();
			if (d < R && d < p.norm() - 1e-3)
				return std::max(0.0, len - 0.05);
		}
	}
	return 1.0;
}

std::optional<double> escapeHeading(
    const std::vector<TPoint2D>& obstacles, double robotRadius, double step)
{
	auto clearance = [&](const TPoint2D& c)
	{
		double m = std::numeric_limits<double>::infinity();
		for (const auto& p : obstacles)
			m = std::min(m, (p - c).norm());
		return m;
	};
	std::optional<double> best;
	double bestClearance = clearance({0, 0}) + kEscapeGain;
	std::vector<TPoint2D> turned(obstacles.size());
	for (int k = 0; k < kEscapeHeadings; k++)
	{
		const double a = wrapToPi(2 * M_PI * k / kEscapeHeadings);
		const double c = std::cos(a), s = std::sin(a);
		for (size_t i = 0; i < obstacles.size(); i++)
			turned[i] = {
			    c * obstacles[i].x + s * obstacles[i].y,
			    -s * obstacles[i].x + c * obstacles[i].y};
		if (safeSpeed(turned, kEscapeSpeed, 0, robotRadius) < step)
			continue;  // not `step` free for the footprint
		const double end = clearance({step * c, step * s});
		if (end > bestClearance)
		{
			bestClearance = end;
			best = a;
		}
	}
	return best;
}

bool CGvgExplorer::escapeStep(
    const TPose2D& odometry, const std::vector<TPoint2D>& near, double& v,
    double& w)
{
	if (!m_escapeHeading)
		return false;
	const double moved =
	    std::hypot(odometry.x - m_escapeFrom.x, odometry.y - m_escapeFrom.y);
	const double err = wrapToPi(*m_escapeHeading - odometry.phi);
	w = std::clamp(1.5 * err, -m_opts.max_w, m_opts.max_w);
	v = 0;
	if (std::abs(err) > kEscapeAligned)
		return true;  // turning to it in place
	const double safe = safeSpeed(near, kEscapeSpeed, w, m_opts.robot_radius);
	if (moved < kEscapeDistance && safe >= 0.02 &&
	    m_time - m_escapeStart < kEscapeTime)
	{
		v = std::min(kEscapeSpeed, safe);
		return true;
	}
	m_escapeHeading.reset();
	m_escapeEnd = m_time;
	v = w = 0;
	return false;
}

bool scanSeesBeyond(
    const mrpt::obs::CObservation2DRangeScan& scan,
    const mrpt::poses::CPose2D& robot, const TPoint2D& p, double margin)
{
	const size_t N = scan.getScanSize();
	if (N < 2)
		return false;
	TPoint2D r;
	robot.inverseComposePoint(p.x, p.y, r.x, r.y);
	const double sx = scan.sensorPose.x(), sy = scan.sensorPose.y();
	const double range = std::hypot(r.x - sx, r.y - sy);
	double a = wrapToPi(std::atan2(r.y - sy, r.x - sx) - scan.sensorPose.yaw());
	if (!scan.rightToLeft)
		a = -a;
	const double half = scan.aperture / 2;
	if (std::abs(a) > half)
		return false;
	const long i = std::lround((a + half) / (scan.aperture / (N - 1)));
	for (long j = i - 1; j <= i + 1; j++)
		if (j < 0 || j >= static_cast<long>(N) ||
		    !scan.getScanRangeValidity(j) ||
		    scan.getScanRange(j) <= range + margin)
			return false;
	return true;
}

void CGvgExplorer::forgetSeenThrough(
    const mrpt::obs::CObservation2DRangeScan& scan,
    const mrpt::poses::CPose2D& robot)
{
	// A remembered return in the field of view that the beams around its
	// bearing now see beyond is gone, as a costmap clears along its rays:
	// the odometry drifted since (turns on the spot smear the memory, and
	// a robot turning to and fro among chairs ends up walled in by ghosts),
	// or it was noise.
	for (auto it = m_nearObstacles.begin(); it != m_nearObstacles.end();)
		if (scanSeesBeyond(scan, robot, it->second, kSeenThroughMargin))
			it = m_nearObstacles.erase(it);
		else
			++it;
}

void CGvgExplorer::rememberObstacles(
    const mrpt::obs::CObservation2DRangeScan& scan, const TPose2D& odometry)
{
	// Near returns kept while the robot stays near them (odometry frame, one
	// per cell): the laser sees only ahead, an arc also sweeps beside the
	// robot, and a robot creeping or turning on the spot has long left the
	// scans that saw what is now beside it.
	const mrpt::poses::CPose2D robot(odometry);
	forgetSeenThrough(scan, robot);
	for (const auto& q : laser::filterScan(scan, m_opts.filter).points)
	{
		if (std::hypot(q.x - scan.sensorPose.x(), q.y - scan.sensorPose.y()) >
		    kNearReturn)
			continue;
		TPoint2D p;
		robot.composePoint(q.x, q.y, p.x, p.y);
		const auto key = std::make_pair(
		    static_cast<long>(std::floor(p.x / kObstacleCell)),
		    static_cast<long>(std::floor(p.y / kObstacleCell)));
		m_nearObstacles.emplace(key, p);
	}
	for (auto it = m_nearObstacles.begin(); it != m_nearObstacles.end();)
		if (std::hypot(it->second.x - odometry.x, it->second.y - odometry.y) >
		    kObstacleMemory)
			it = m_nearObstacles.erase(it);
		else
			++it;
}

void CGvgExplorer::step(const TRobotScan& in, double& v, double& w)
{
	control(in, v, w);
	if (!in.scan)
		return;
	// The near returns are remembered in the odometry frame with its heading
	// corrected by the walls: a turn on the spot errs by 3 % of its angle,
	// and in the raw frame a few turns among chairs wall the robot in with
	// ghosts of what it saw before.
	const TPose2D odometry = m_odometry;
	rememberObstacles(*in.scan, odometry);
	// Time since the last step, turns in place included (they must not
	// count as blocked time).
	const double dt = m_lastStepTime ? in.time - *m_lastStepTime : 0;
	m_lastStepTime = in.time;
	if (m_done || (v <= 0 && !m_escapeHeading))
		return;
	// A safety layer under every decision: never drive into what is near.
	const mrpt::poses::CPose2D robot(odometry);
	std::vector<TPoint2D> near;
	near.reserve(m_nearObstacles.size());
	double clearance = std::numeric_limits<double>::infinity();
	for (const auto& [cell, p] : m_nearObstacles)
	{
		TPoint2D q;
		robot.inverseComposePoint(p.x, p.y, q.x, q.y);
		near.push_back(q);
		clearance = std::min(clearance, q.norm());
	}
	if (escapeStep(odometry, near, v, w) || v <= 0)
		return;
	const double safe = safeSpeed(near, v, w, m_opts.robot_radius);
	if (safe >= kCreepSpeed || v < 0.02)
	{
		m_blockedTime = 0;
		v = std::min(v, safe);
		return;
	}
	// Blocked for a second (the target lies in a corner, the robot faces a
	// wall on a dead end or a door post beside the doorway), or creeping
	// for 3 s (the GVG squeezes between chairs): back onto the GVG, else
	// turn round in place, then go on.
	m_blockedTime += dt;
	const bool creeping = safe >= 0.02;
	v = creeping ? safe : 0;
	if (m_blockedTime <= (creeping ? 3.0 : 1.0))
		return;
	m_blockedTime = 0;
	if (m_mode != "frontier" && m_centreUntil < in.time - kCentreTime)
	{
		// First steer onto the GVG's nearest point for kCentreTime; blocked
		// again within kCentreTime of that, escape or turn round.
		m_centreUntil = in.time + kCentreTime;
		return;
	}
	// Pinned beside obstacles (a table leg at each shoulder): turning round
	// or planning again leaves it there. First the access step's gradient
	// ascent: a short straight move where the clearance grows.
	if (clearance < m_opts.safety_distance &&
	    m_time - m_escapeEnd > kEscapeWindow)
		if (const auto h =
		        escapeHeading(near, m_opts.robot_radius, kEscapeDistance))
		{
			m_escapeHeading = wrapToPi(*h + odometry.phi);
			m_escapeFrom = {odometry.x, odometry.y};
			m_escapeStart = m_time;
			v = w = 0;
			if (logger)
				logger(
				    "pinned at " + std::to_string(clearance) +
				    " m: escaping towards " +
				    std::to_string(int(mrpt::RAD2DEG(*h))) + " deg");
			return;
		}
	m_heading = wrapToPi(m_path.back().phi + M_PI);
	m_headingSet = true;
	m_turning = true;
}

void CGvgExplorer::control(const TRobotScan& in, double& v, double& w)
{
	v = w = 0;
	m_time = in.time;
	if (in.scan)
		m_odometry = m_headingCorrection.update(*in.scan, in.odometry);
	TPose2D pose = m_correction + m_odometry;
	if (in.scan && m_scanMatcher.due(pose))
	{
		// The walls seen so far pull the pose back where the odometry's
		// translation drifted; the correction is kept in m_correction.
		const auto fs = laser::filterScan(*in.scan, m_opts.filter);
		const TPose2D matched = m_scanMatcher.update(
		    fs, laser::segmentScan(fs, m_opts.segmentation), pose);
		if (matched.x != pose.x || matched.y != pose.y ||
		    matched.phi != pose.phi)
		{
			m_correction =
			    (mrpt::poses::CPose2D(matched) +
			     (mrpt::poses::CPose2D() - mrpt::poses::CPose2D(m_odometry)))
			        .asTPose();
			pose = m_correction + m_odometry;
		}
	}
	if (!m_path.empty())
	{
		const double d =
		    std::hypot(pose.x - m_path.back().x, pose.y - m_path.back().y);
		m_travelled += d;
		m_sinceFix += d;
	}
	m_path.push_back(pose);
	m_edgePath.push_back({pose.x, pose.y});
	if (in.scan)
		m_openSpaces.insertScan(*in.scan, pose);
	if (m_done || !in.scan)
		return;
	checkProgress(pose);
	if (m_done)
		return;
	if (m_mode == "frontier")
	{
		frontierStep(pose, v, w);
		return;
	}

	// The local GVG, recomputed after some motion and moved into the
	// current robot frame in between.
	const bool recompute =
	    !m_gvgPose ||
	    std::hypot(pose.x - m_gvgPose->x, pose.y - m_gvgPose->y) >=
	        m_opts.recompute_travel ||
	    std::abs(wrapToPi(pose.phi - m_gvgPose->phi)) >=
	        mrpt::DEG2RAD(m_opts.recompute_rotation_deg);
	if (recompute)
	{
		m_scan = laser::filterScan(*in.scan, m_opts.filter);
		const auto seg = laser::segmentScan(m_scan, m_opts.segmentation);
		m_gvg = computeLocalGvg(m_scan, seg, m_opts.localGvg);
		m_gvgPose = pose;
		m_walls.clear();
		for (const auto& sg : seg.segments)
		{
			const TPoint2D d = sg.p1 - sg.p0;
			if (d.norm() >= kMinWallLength)
				m_walls.emplace_back(
				    laser::wrapHalfPi(std::atan2(d.y, d.x) + pose.phi),
				    d.norm());
		}
	}
	const laser::TFilteredScan& fs = m_scan;
	TLocalGvg L = m_gvg;
	if (!recompute)
	{
		const TPose2D rel = pose - *m_gvgPose;  // now, in the GVG's frame
		const double rc = std::cos(rel.phi), rs = std::sin(rel.phi);
		auto move = [&](const TPoint2D& p)
		{
			const double dx = p.x - rel.x, dy = p.y - rel.y;
			return TPoint2D(rc * dx + rs * dy, -rs * dx + rc * dy);
		};
		for (auto& [a, b] : L.edges)
		{
			a = move(a);
			b = move(b);
		}
		// Exits of junctions come from the branch votes; a dead end's
		// bearing is checked against the seen space (enclosedDeadEnd).
		for (auto* list : {&L.meetPoints, &L.deadEnds})
			for (auto& m : *list)
			{
				m.position = move(m.position);
				for (auto& q : m.vertices)
					q = move(q);
				for (auto& b : m.exitBearings)
					b = wrapToPi(b - rel.phi);
			}
	}
	if (m_look)
	{
		lookStep(L, recompute, pose, v, w);
		return;
	}
	const double c = std::cos(pose.phi), s = std::sin(pose.phi);
	auto toWorld = [&](const TPoint2D& p) {
		return TPoint2D(pose.x + c * p.x - s * p.y, pose.y + s * p.x + c * p.y);
	};
	auto toRobot = [&](const TPoint2D& p)
	{
		const double dx = p.x - pose.x, dy = p.y - pose.y;
		return TPoint2D(c * dx + s * dy, -s * dx + c * dy);
	};
	double nearestObstacle = std::numeric_limits<double>::infinity();
	for (const auto& p : fs.points)
		nearestObstacle = std::min(nearestObstacle, TPoint2D(p.x, p.y).norm());
	if (!m_headingSet)
	{
		m_heading = pose.phi;
		m_headingSet = true;
	}

	// Track the upcoming meet-point or dead end (odometry frame).
	const double fromLastNode =
	    std::hypot(pose.x - m_lastNodePos.x, pose.y - m_lastNodePos.y);
	const bool justLeft =
	    m_prevNode >= 0 && fromLastNode < m_opts.leave_distance;
	// Back at the node just left (a branch into a corner, given up): that
	// is an arrival too, or the robot tours the place for ever.
	if (m_prevNode >= 0 && fromLastNode > m_opts.leave_distance + kAwayDistance)
		m_wentAway = true;
	std::optional<TCandidate> seen;
	double seenDist = m_opts.detect_distance;
	auto consider = [&](const TLocalMeetPoint& m, bool deadEnd)
	{
		const TPoint2D pw = toWorld(m.position);
		if (m_prevNode >= 0 && !m_wentAway &&
		    (pw - m_lastNodePos).norm() < m_opts.leave_distance)
			return;
		if (m.position.x < -0.3)
			return;  // behind
		const double d = m.position.norm();
		if (d >= seenDist)
			return;
		// No wall is nearer to the node just left than its clearance: a
		// dead end inside that disc is a partial view (a hall seen while
		// turning), not the end of a corridor.
		if (deadEnd && m_prevNode >= 0 &&
		    (pw - m_lastNodePos).norm() < m_graph.nodes[m_prevNode].clearance)
			return;
		if (deadEnd && !enclosedDeadEnd(
		                   pw, m.clearance, m.exitBearings.front() + pose.phi))
			return;
		if (deadEnd && lookedThrough(pw))
			return;
		// On a known edge the path goes on: no dead end before its end (a
		// door niche beside it looks like one).
		if (deadEnd && !m_travelPath.empty() &&
		    (pw - m_travelPath.back()).norm() > m_opts.same_node_distance)
			return;
		TCandidate cand;
		cand.position = pw;
		cand.clearance = m.clearance;
		cand.deadEnd = deadEnd;
		for (const auto& q : m.vertices)
			cand.vertices.push_back(toWorld(q));
		seen = cand;
		seenDist = d;
	};
	// Off the GVG (accessing it) the local junctions of partial views are
	// not ones the robot is driving through.
	if (!justLeft && m_mode != "access")
	{
		for (const auto& m : L.meetPoints)
			consider(m, false);
		for (const auto& m : L.deadEnds)
			consider(m, true);
	}
	if (seen)
	{
		const double dist = seenDist;
		if (m_candidate && (m_candidate->position - seen->position).norm() <
		                       m_opts.track_distance)
		{
			// The same meet-point: average its position; keep the exits of
			// the fullest view from afar (near it, the branch behind the
			// robot leaves the field of view).
			auto& c = *m_candidate;
			c.seen++;
			if (dist < m_opts.near_distance)
				c.seenNear++;
			// Near views are the accurate ones: their mean is the position
			// (one view's vertex moves by ~0.2 m with what is in sight).
			if (dist < m_opts.near_distance && c.seenNear > 1)
				c.position = c.position +
				             (seen->position - c.position) * (1.0 / c.seenNear);
			else if (dist < m_opts.near_distance || c.seenNear == 0)
				c.position = seen->position;
			c.clearance = seen->clearance;
			if (dist < m_opts.near_distance && !seen->deadEnd)
				c.seenJunction++;
			if (recompute && dist < m_opts.near_distance && !seen->deadEnd)
				notePair(c, *seen);
			// A junction seen near is no dead end, whatever a view says.
			c.deadEnd = seen->deadEnd && c.seenJunction == 0;
		}
		else
		{
			// An established candidate ahead is replaced only by a nearer
			// sighting seen twice: the robot reaches the nearer one first.
			const bool established = m_candidate &&
			                         m_candidate->seenNear >= 2 &&
			                         toRobot(m_candidate->position).x > 0;
			const bool farther =
			    established && dist > toRobot(m_candidate->position).norm();
			// A reused GVG sees the same thing again: no new evidence.
			const bool confirmed =
			    recompute && m_challenger &&
			    (m_challenger->position - seen->position).norm() <
			        m_opts.track_distance;
			if (established && (farther || !confirmed))
			{
				if (recompute && !farther)
					m_challenger = seen;
			}
			else
			{
				m_candidate = seen;
				m_candidate->seen = confirmed ? 2 : 1;
				m_candidate->seenNear = dist < m_opts.near_distance ? 1 : 0;
				m_candidate->seenJunction =
				    dist < m_opts.near_distance && !seen->deadEnd ? 1 : 0;
				if (recompute && dist < m_opts.near_distance && !seen->deadEnd)
					notePair(*m_candidate, *seen);
				m_challenger.reset();
			}
		}
		// Votes from fresh GVGs only: a reused one repeats its evidence.
		if (recompute && dist < 2.5 &&
		    (m_candidate->position - seen->position).norm() <
		        m_opts.track_distance)
			voteBranches(*m_candidate, L, pose);
	}
	else if (
	    m_candidate &&
	    (toRobot(m_candidate->position)).norm() > m_opts.detect_distance)
		m_candidate.reset();

	if (m_candidate)
	{
		const double d = toRobot(m_candidate->position).norm();
		const double gate = m_candidate->deadEnd ? m_opts.arrive_distance + 0.15
		                                         : m_opts.arrive_distance;
		// Arrived: on it, or just past it (the pursuit may round a corner
		// a little away from the vertex).
		const bool passed =
		    toRobot(m_candidate->position).x < 0 && d < 2.5 * gate;
		const bool ready = (d < gate || passed) &&
		                   m_candidate->seen >= m_opts.min_observations &&
		                   m_candidate->seenNear >= 2;
		if (ready)
			m_candidate->exits = exitsOf(*m_candidate, pose);
		// A room's end seen from its door: half of the room is behind the
		// robot (the GVG may go on round a door leaf). Look round first;
		// once per edge (one end seen from the other goes on to the first).
		if (ready && m_candidate->deadEnd &&
		    m_candidate->clearance >= kLookClearance && !m_passedThrough)
		{
			m_look = *m_candidate;
			m_lookDeadEnds.clear();
			m_lookAxisEnds.clear();
			m_lookJunctions.clear();
			m_lookTurned = 0;
			m_lookLastPhi.reset();
			m_candidate.reset();
			m_challenger.reset();
			w = m_opts.max_w;
			return;
		}
		// A junction with fewer than three exits from its branch votes is
		// not recorded yet (one with only the way in sent the robot back,
		// its corridors never followed). The pursuit still stops on it:
		// slowing there brings the fresh views that vote for its branches
		// (without the stop, Intel seed 1 fell from P/R 0.88/0.64 to
		// 0.62/0.39); past it, it is dropped.
		if (ready && !m_candidate->deadEnd && m_candidate->exits.size() < 3)
		{
			if (passed)
			{
				if (logger)
					logger(
					    "junction at (" +
					    std::to_string(m_candidate->position.x) + ", " +
					    std::to_string(m_candidate->position.y) +
					    ") passed with " +
					    std::to_string(m_candidate->exits.size()) +
					    " exits: dropped");
				m_candidate.reset();
			}
		}
		else if (ready)
		{
			if (logger)
			{
				std::string vs;
				for (const auto& [b, n] : m_candidate->branchVotes)
					vs += " " +
					      std::to_string(static_cast<int>(mrpt::RAD2DEG(b))) +
					      ":" + std::to_string(n);
				logger(
				    "candidate " +
				    std::string(
				        m_candidate->deadEnd ? "dead end" : "junction") +
				    " at (" + std::to_string(m_candidate->position.x) + ", " +
				    std::to_string(m_candidate->position.y) + ") seen " +
				    std::to_string(m_candidate->seen) + " near " +
				    std::to_string(m_candidate->seenNear) + " votes" + vs +
				    " pair views " + std::to_string(m_candidate->pairViews) +
				    "/" +
				    std::to_string(
				        m_candidate->pairViews + m_candidate->singleViews));
			}
			m_mode = "follow";
			if (const auto pair = splitPair(*m_candidate, pose))
				arrive(pair->first, pose, &pair->second);
			else
				arrive(*m_candidate, pose);
			m_candidate.reset();
			m_challenger.reset();
			if (m_done)
				return;
		}
	}

	if (m_turning)
	{
		const double err = wrapToPi(m_heading - pose.phi);
		if (std::abs(err) > 0.2)
		{
			v = 0;
			w = std::clamp(1.5 * err, -m_opts.max_w, m_opts.max_w);
			return;
		}
		m_turning = false;
	}
	std::vector<TPoint2D> stops;
	if (m_candidate)
		stops.push_back(toRobot(m_candidate->position));
	// On a known edge, its recorded path picks the branch and the local GVG
	// keeps the robot centred (the path is off by the odometry's drift,
	// too much for a door).
	std::optional<TPoint2D> travel;
	if (m_mode == "follow" && !m_travelPath.empty())
	{
		travel = travelTarget(pose);
		if (!travel && m_travelEndReached && arriveAtPlannedNode(pose))
			return;
	}
	double heading = wrapToPi(m_heading - pose.phi);
	if (justLeft && !travel && m_prevExit >= 0 &&
	    hasNeighbourExit(m_graph.nodes[m_prevNode], m_prevExit))
	{
		// Aim at where the chosen exit crosses the exit circle: from beside
		// the node, its bearing alone picks the wrong branch at a fork
		// close by (two offset doors merged into one node, their exits
		// 45 deg apart).
		const auto& n = m_graph.nodes[m_prevNode];
		const double b = n.exits[m_prevExit].bearing;
		const TPoint2D to = toRobot(
		    {n.pose.x + m_opts.exit_circle_radius * std::cos(b),
		     n.pose.y + m_opts.exit_circle_radius * std::sin(b)});
		if (to.norm() > kExitAimReached)
			heading = std::atan2(to.y, to.x);
	}
	if (travel)
	{
		const TPoint2D t = toRobot(*travel);
		heading = std::atan2(t.y, t.x);
	}
	TPoint2D nearest;
	auto target = gvgTarget(L, heading, m_opts.lookahead, stops, &nearest);
	if (travel && target &&
	    std::abs(wrapToPi(std::atan2(target->y, target->x) - heading)) >
	        kTravelDeviation)
		target = toRobot(*travel);  // the GVG goes elsewhere: the path
	// Blocked (beside a door post, off its centre line): onto the GVG
	// first, where the clearance is largest, then on along it.
	const bool centring =
	    target && m_time < m_centreUntil && nearest.norm() > kCentred;
	if (centring)
		target = nearest;
	if (m_mode == "access")
	{
		// Gradient ascent on the distance to the nearest obstacle, over the
		// scans seen since the start: with a 180 deg laser the nearest
		// obstacle is soon behind, and a scan alone would make the robot
		// turn back and forth forever.
		for (size_t i = 0; i < fs.points.size(); i += 4)
			m_accessMemory.push_back(toWorld({fs.points[i].x, fs.points[i].y}));
		if (m_accessMemory.size() > kAccessMemory)
			m_accessMemory.erase(
			    m_accessMemory.begin(), m_accessMemory.end() - kAccessMemory);
		double d1 = std::numeric_limits<double>::infinity();
		TPoint2D u1;
		for (const auto& pw : m_accessMemory)
		{
			const TPoint2D q = toRobot(pw);
			if (q.norm() < d1)
			{
				d1 = q.norm();
				u1 = q * (1.0 / std::max(d1, 1e-6));
			}
		}
		// A 180 deg laser sees all around after half a turn: in an open
		// space (nothing near), look first.
		if (m_accessLastPhi)
			m_accessTurned += std::abs(wrapToPi(pose.phi - *m_accessLastPhi));
		m_accessLastPhi = pose.phi;
		if (m_accessTurned < M_PI && d1 > kOpenSpaceDistance)
		{
			w = m_opts.max_w;
			return;
		}
		if (!std::isfinite(d1))
			return;
		// On the GVG when a second obstacle, in another direction (> 60 deg
		// away: the same wall there is at least 2 x d1), is about as near.
		double d2 = std::numeric_limits<double>::infinity();
		for (const auto& pw : m_accessMemory)
		{
			const TPoint2D q = toRobot(pw);
			const double r = q.norm();
			if (r < d2 && q.x * u1.x + q.y * u1.y < 0.5 * r)
				d2 = r;
		}
		if (target && d2 - d1 < kRidgeTolerance)
			m_mode = "follow";
		else
		{
			steerTowards(u1 * -1.0, m_opts, v, w);
			return;
		}
	}
	if (!target && travel)
		target = toRobot(*travel);
	if (!target)
	{
		// The local GVG can vanish for a few scans (at the mouth of a
		// junction the walls are at the edge of the field of view): go on
		// to the meet-point ahead, or to the last target.
		if (m_candidate && toRobot(m_candidate->position).norm() < 2.0)
			steerTowards(toRobot(m_candidate->position), m_opts, v, w);
		else if (
		    m_lastTarget && toRobot(*m_lastTarget).norm() > 0.1 &&
		    toRobot(*m_lastTarget).norm() < 1.5)
			steerTowards(toRobot(*m_lastTarget), m_opts, v, w);
		else
			w = 0.5;  // no GVG in sight: turn to look around
		return;
	}
	m_lastTarget = toWorld(*target);
	steerTowards(*target, m_opts, v, w);
	// Follow curves: the desired heading becomes the GVG direction here,
	// except right after leaving a node through a chosen exit.
	if (!justLeft && !centring && target->norm() > 0.2)
		m_heading = wrapToPi(pose.phi + std::atan2(target->y, target->x));
	// Near obstacles: slow down.
	if (nearestObstacle < m_opts.safety_distance)
		v *= std::max(
		    0.0, (nearestObstacle - 0.2) / (m_opts.safety_distance - 0.2));
}

}  // namespace gvgmap::gvg
