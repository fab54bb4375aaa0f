/* gvgmap: the closed exploration loop of section 2 of the paper: the robot
 * builds the GVG while it moves along it.
 *  - access: gradient ascent on the distance to the nearest obstacle (move
 *    straight away from it) until the robot is on the local GVG;
 *  - edge following: pure pursuit of a point `lookahead` ahead on the local
 *    GVG of the current scan (the exact segment Voronoi of the laser
 *    segments, gvg/localGvg.h): the robot keeps equidistant to its two
 *    closest obstacles, in corridors and in open spaces alike;
 *  - meet-points: the upcoming local meet-point (or dead end) is tracked
 *    over scans in the odometry frame; the target stops on it; when the
 *    robot arrives, the node is matched to a known one (re-visit: within
 *    same_node_distance) or created with its exits, the arrival exit and
 *    the edge just travelled are recorded;
 *  - next exit: an unexplored exit of this node, else the nearest node with
 *    one (planNextExit, Dijkstra over known edges), reached along known
 *    edges; done when no exit is left unexplored.
 * One scan in, one velocity command out: the same loop drives a simulated
 * or a real base through gvg::IRobot. */
#pragma once

#include <gvgmap/gvg/IRobot.h>
#include <gvgmap/gvg/TGvgGraph.h>
#include <gvgmap/gvg/explorationPlanning.h>
#include <gvgmap/gvg/frontiers.h>
#include <gvgmap/gvg/layout.h>
#include <gvgmap/gvg/localGvg.h>
#include <gvgmap/gvg/openSpaces.h>
#include <gvgmap/gvg/seenJunctions.h>
#include <gvgmap/laser/CScanMatcher.h>
#include <gvgmap/laser/CWallHeading.h>
#include <gvgmap/laser/scanFilter.h>
#include <gvgmap/laser/segmentation.h>
#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/poses/CPose2D.h>

#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace gvgmap::gvg
{
struct TExplorerOptions : public mrpt::config::CLoadableOptions
{
	laser::TScanFilterOptions filter;
	laser::TSegmentationOptions segmentation;
	TLocalGvgOptions localGvg;
	laser::TWallHeadingOptions heading;  //!< [heading_correction]
	/** [layout] of the map written at the end: the nodes are held tightly
	 * where the robot placed them (it re-localises on-line; the edges'
	 * odometry drifts more: Intel seeds 1-30 junction P/R 0.919/0.871 with
	 * 0.3 m, 0.931/0.882 with 0.03 m; 0.01 m scores as the robot's own
	 * poses do), and edges off the consensus are downweighted */
	TLayoutOptions layout = []
	{
		TLayoutOptions o;
		o.prior_sigma = 0.01;
		o.robust_rounds = 5;
		return o;
	}();
	laser::TScanMatcherOptions scanMatching;  //!< [scan_matching]
	TOpenSpaceOptions openSpaces;             //!< [open_spaces]
	TFrontierOptions frontiers;               //!< [frontiers]
	double max_v = 0.5;                       //!< [m/s]
	double max_w = 1.0;                       //!< [rad/s]
	double lookahead = 0.7;                   //!< [m] along the local GVG
	double arrive_distance = 0.25;            //!< [m] at a meet-point
	double leave_distance = 1.0;  //!< [m] the node just left is ignored nearer
	double same_node_distance = 1.2;  //!< [m] re-visit gate (odometry)
	/** [m] error of a meet-point position seen on a re-visit: the position
	 * correction weighs it against the odometry drift since the last one */
	double node_position_sigma = 0.2;
	double node_heading_sigma_deg = 0.3;  //!< [deg] idem, its heading
	/** Drift of the odometry (heading corrected with the walls) per metre
	 * driven, position [m/m] and heading [deg/m]: how much a re-visit may
	 * correct it (0.005, 0.02) */
	double odometry_drift = 0.005;
	double odometry_heading_drift_deg = 0.02;
	double detect_distance = 4.0;   //!< [m] meet-points tracked nearer
	double turn_in_place_deg = 50;  //!< larger heading errors: rotate only
	double safety_distance = 0.35;  //!< [m] slow down nearer to an obstacle
	/** [m] footprint radius: no forward speed with an obstacle closer than
	 * this (plus 5 cm) in the swept path ahead (0.25) */
	double robot_radius = 0.25;
	double open_space_clearance = 2.0;  //!< [m] nodes typed open_space
	/** Scans that must see a meet-point (within track_distance of the same
	 * place) before the robot stops on it (3) */
	int min_observations = 3;
	double track_distance = 0.5;  //!< [m]
	/** The local GVG (the costly part of a step) is recomputed after this
	 * much motion, and reused, moved into the robot frame, in between
	 * (0.08 m, 4.5 deg) */
	double recompute_travel = 0.08;
	double recompute_rotation_deg = 4.5;
	/** A meet-point must be seen this near (twice) before arrival: far
	 * views of a wall with sparse returns show false junctions (1.6) */
	double near_distance = 1.6;
	/** [m] radius of the circle whose crossings by the local GVG give the
	 * exits of a meet-point (1.0) */
	double exit_circle_radius = 1.0;
	/** At the end of a run, a junction of the local GVG seen at least this
	 * often (within 2.5 m) but not recorded, 0.5 m to same_node_distance +
	 * 0.3 m from a recorded one and seen half as often as it, becomes a
	 * node (the second of two junctions that close, taken for the first);
	 * 0: off (5) */
	int seen_junction_views = 5;

	TExplorerOptions();
	void loadFromConfigFile(
	    const mrpt::config::CConfigFileBase& c,
	    const std::string& section) override;
	void saveToConfigFile(
	    mrpt::config::CConfigFileBase& c,
	    const std::string& section) const override;
};

/** Pure pursuit of a target in the robot frame (the control law, exposed
 * for tests): rotates in place when the target is more than
 * turn_in_place_deg off the heading. */
void steerTowards(
    const mrpt::math::TPoint2D& targetRobotFrame, const TExplorerOptions& o,
    double& v, double& w);

/** The point `length` ahead along the local GVG pieces from the point
 * nearest to the robot, choosing at forks the branch nearest to `heading`
 * (robot frame) and stopping on any of `stops`. nullopt when there is no
 * local GVG. `nearest` receives that nearest point (robot frame). */
std::optional<mrpt::math::TPoint2D> gvgTarget(
    const TLocalGvg& gvg, double heading, double length,
    const std::vector<mrpt::math::TPoint2D>& stops,
    mrpt::math::TPoint2D* nearest = nullptr);

/** The forward speed allowed for the command (v, w) by obstacle points
 * (robot frame): the free length of the arc it describes before the
 * footprint (robot_radius plus 3 cm) comes nearer to a point it is
 * approaching, minus 5 cm, per second (at most 1). */
double safeSpeed(
    const std::vector<mrpt::math::TPoint2D>& obstacles, double v, double w,
    double robotRadius);

/** Gradient ascent on the clearance for a pinned robot: the straight
 * heading (robot frame) along which `step` metres are free for the footprint
 * and end farthest from the obstacle points (robot frame), if that is
 * farther than now; nullopt else. */
std::optional<double> escapeHeading(
    const std::vector<mrpt::math::TPoint2D>& obstacles, double robotRadius,
    double step);

/** Whether `scan`, taken with the robot at `robot`, sees beyond the point
 * `p` (both in one frame) by more than `margin` [m]: the beam through it
 * and both its neighbours return farther. False outside the field of view
 * and where a beam returns nothing. */
bool scanSeesBeyond(
    const mrpt::obs::CObservation2DRangeScan& scan,
    const mrpt::poses::CPose2D& robot, const mrpt::math::TPoint2D& p,
    double margin);

class CGvgExplorer
{
public:
	explicit CGvgExplorer(const TExplorerOptions& o = TExplorerOptions());

	/** One control step; returns the velocity command. */
	void step(const TRobotScan& in, double& v, double& w);
	bool done() const { return m_done; }
	const TGvgGraph& graph() const { return m_graph; }
	/** The graph with the extent of its open spaces (their outlines in the
	 * seen free space, see openSpaces.h): the map to keep at the end. */
	TGvgGraph graphWithOpenSpaces() const;
	/** The free space the laser saw (odometry frame). */
	const COpenSpaceMapper& seenSpace() const { return m_openSpaces; }
	/** access | follow | done */
	const std::string& mode() const { return m_mode; }
	size_t remainingExits() const { return m_graph.countUnexploredExits(); }
	/** Receives one line per decision (arrivals, plans), for --verbose. */
	std::function<void(const std::string&)> logger;
	/** Odometry poses of every step (the driven path). */
	const std::vector<mrpt::math::TPose2D>& path() const { return m_path; }

private:
	struct TCandidate
	{
		mrpt::math::TPoint2D position;  //!< odometry frame
		std::vector<double> exits;      //!< bearings, odometry frame
		/** Of them, branches seen whole to their end: explored when the
		 * node is created */
		std::vector<double> seenExits;
		double clearance = 0;
		bool deadEnd = false;
		int seen = 0;  //!< scans that saw it (arrival needs min_observations)
		int seenNear = 0;      //!< of them, within near_distance
		int seenJunction = 0;  //!< near views of degree >= 3
		/** Branch directions seen crossing a circle around it (odometry
		 * bearing, votes): its exits, measured over the approach. */
		std::vector<std::pair<double, int>> branchVotes;
		/** The local GVG's merged vertices in the last view (odometry
		 * frame; see TLocalMeetPoint::vertices). */
		std::vector<mrpt::math::TPoint2D> vertices;
		/** Fresh near views of a junction showing two T junctions 0.4-0.8 m
		 * apart (offset doors), at their mean positions, and those showing
		 * one. */
		int pairViews = 0, singleViews = 0;
		mrpt::math::TPoint2D pairA, pairB;
	};
	/** Counts a fresh near view `v` of candidate `c` (see pairViews). */
	void notePair(TCandidate& c, const TCandidate& v) const;
	/** Two T junctions seen as one (offset doors): the one nearer the robot
	 * and the other, each with the exits nearer to it and the way to the
	 * other; nullopt when the views do not show such a pair. */
	std::optional<std::pair<TCandidate, TCandidate>> splitPair(
	    const TCandidate& c, const mrpt::math::TPose2D& pose) const;
	void voteBranches(
	    TCandidate& c, const TLocalGvg& L,
	    const mrpt::math::TPose2D& pose) const;
	/** The way the robot came into `at`: the bearing to where the driven
	 * path last crossed the exit circle (else the reverse heading). */
	double arrivalBearing(
	    const mrpt::math::TPoint2D& at, const mrpt::math::TPose2D& pose) const;
	std::vector<double> exitsOf(
	    const TCandidate& c, const mrpt::math::TPose2D& pose) const;
	/** `partner`: the second junction of a pair (splitPair()), recorded
	 * with an edge to this one. */
	void arrive(
	    const TCandidate& c, const mrpt::math::TPose2D& pose,
	    const TCandidate* partner = nullptr);
	/** The partner of node `id` as node: a known one nearer to it than to
	 * `id`, else a new one; `offset` is its position from the candidate of
	 * `id`, in the odometry frame, turned by frameDelta into the node's. */
	void addPartner(
	    uint32_t id, const TCandidate& partner,
	    const mrpt::math::TPoint2D& offset, double frameDelta,
	    const mrpt::math::TPose2D& pose);
	void control(const TRobotScan& in, double& v, double& w);
	/** Ends a look round and the once-per-edge pass through (a new edge, a
	 * re-plan). */
	void endLook();
	/** Whether `p` is where a look round found the GVG going on. */
	bool lookedThrough(const mrpt::math::TPoint2D& p) const;
	/** One step of the look round at m_look: turn, collect the dead ends
	 * fresh local GVGs show beyond it; after about 200 deg, record the dead
	 * end, or follow the GVG on to one seen beyond. */
	void lookStep(
	    const TLocalGvg& L, bool fresh, const mrpt::math::TPose2D& pose,
	    double& v, double& w);
	uint32_t addOrMatchNode(
	    const TCandidate& c, const mrpt::math::TPose2D& pose, bool& isNew);
	uint32_t createNode(const TCandidate& c, const mrpt::math::TPose2D& pose);
	/** After exits were added or removed: the node's degree and type. */
	void exitsChanged(TMeetPoint& n, bool deadEnd) const;
	/** Whether the last local GVG shows a junction apart from `candidate`
	 * and much nearer to the known `node`: then the candidate is not a
	 * re-visit of it (a T junction 1 m from an offset-door pair). */
	bool seenElsewhere(
	    const mrpt::math::TPoint2D& node,
	    const mrpt::math::TPoint2D& candidate) const;
	void leaveThrough(uint32_t node, int exit);
	/** The exit of `node` the robot drove through along `bearing`: the
	 * nearest one, or a new one when a junction's nearest is far off (a
	 * branch missed when the node was made; marked explored). */
	int drivenExit(uint32_t node, double bearing);

	TExplorerOptions m_opts;
	TGvgGraph m_graph;
	std::string m_mode = "access";
	bool m_done = false;
	double m_heading = 0;  //!< desired direction, odometry frame
	bool m_headingSet = false;
	/** Turning in place to the chosen exit before following it: the laser
	 * sees only ahead, a side branch is out of view until the robot faces
	 * it. */
	bool m_turning = false;
	int m_prevNode = -1, m_prevExit = -1;
	int m_plannedEdge = -1;  //!< known edge being travelled, -1 if none
	/** Its recorded path (odometry frame), followed instead of the GVG */
	std::vector<mrpt::math::TPoint2D> m_travelPath;
	size_t m_travelIndex = 0;  //!< nearest path point so far
	std::optional<mrpt::math::TPoint2D> travelTarget(
	    const mrpt::math::TPose2D& pose);
	bool m_travelEndReached = false;  //!< travelTarget() reached the end
	bool arriveAtPlannedNode(const mrpt::math::TPose2D& pose);
	std::map<int, int> m_edgeFailures;  //!< edge -> arrivals elsewhere
	std::set<uint32_t> m_avoidEdges;    //!< given up by the planner
	/** (node, exit) -> departures through another exit instead */
	std::map<std::pair<int, int>, int> m_exitFailures;
	std::set<std::pair<uint32_t, int>> m_avoidExits;  //!< given up
	/** (node, exit bearing) left and come back through with no meet-point
	 * reached: dropped at the end (dropSpurExits()) */
	std::set<std::pair<uint32_t, double>> m_cameBackExits;
	/** Junction candidates driven past without enough branch votes: the
	 * junctions seen there may be added from farther away at the end */
	std::vector<mrpt::math::TPoint2D> m_droppedJunctions;
	mrpt::math::TPoint2D m_lastNodePos;
	double m_travelled = 0;  //!< since the last node [m]
	double m_sinceFix = 0;   //!< [m] driven since the last re-localisation
	std::vector<mrpt::math::TPoint2D> m_edgePath;  //!< since the last node
	std::optional<TCandidate> m_candidate;
	/** A sighting away from an established candidate: it replaces the
	 * candidate only when seen again (one odd scan must not make the robot
	 * forget the junction it is entering). */
	std::optional<TCandidate> m_challenger;
	/** An open-space dead end being looked around at (200 deg in place:
	 * a 180 deg laser saw only the half ahead of it). */
	std::optional<TCandidate> m_look;
	double m_lookTurned = 0;  //!< [rad] turned so far
	std::optional<double> m_lookLastPhi;
	/** Dead ends seen beyond it during the turn: position, views. */
	std::vector<std::pair<mrpt::math::TPoint2D, int>> m_lookDeadEnds;
	/** Dead ends seen nearer during the turn (a room's axis), views. */
	std::vector<std::pair<mrpt::math::TPoint2D, int>> m_lookAxisEnds;
	/** Junctions seen during the turn (where the way in meets the axis) */
	std::vector<std::pair<mrpt::math::TPoint2D, int>> m_lookJunctions;
	/** The junction where the way in meets a room's axis, if the look at
	 * `end` saw the axis's two ends either side (else nullopt). */
	std::optional<TCandidate> axisJunction(
	    const TCandidate& end, const mrpt::math::TPose2D& pose) const;
	/** At the end a look sent the robot on to: the junction the look sees
	 * beside where the first look was, which the way in came into from
	 * across (the room's axis goes on beyond it, unexplored), or nullopt. */
	std::optional<TCandidate> wayInJunction(const TCandidate& end) const;
	/** Where a look found the GVG going on (odometry frame): no dead end
	 * there any more. */
	std::vector<mrpt::math::TPoint2D> m_lookedThrough;
	bool m_passedThrough = false;  //!< one on the edge being driven
	std::optional<mrpt::math::TPoint2D> m_lastTarget;  //!< odometry frame
	TLocalGvg m_gvg;  //!< last computed local GVG, robot frame at m_gvgPose
	std::optional<mrpt::math::TPose2D> m_gvgPose;
	laser::TFilteredScan m_scan;  //!< the scan of m_gvg
	std::vector<mrpt::math::TPose2D> m_path;
	double m_blockedTime = 0;  //!< [s] forward motion refused by safeSpeed
	/** [s] until then, blocked: steer onto the nearest GVG point first */
	double m_centreUntil = -std::numeric_limits<double>::infinity();
	/** Pinned (blocked with an obstacle inside the footprint margin): the
	 * robot first turns to, then drives along, this heading (odometry
	 * frame), where the clearance grows, until kEscapeDistance from
	 * m_escapeFrom. */
	std::optional<double> m_escapeHeading;
	mrpt::math::TPoint2D m_escapeFrom;
	double m_escapeStart = 0;  //!< [s]
	/** [s] end of the last escape: blocked again soon after, the robot
	 * reacts as before (back onto the GVG, turn round, plan again) */
	double m_escapeEnd = -std::numeric_limits<double>::infinity();
	/** Overrides (v, w) while escaping; false when there is no escape. */
	bool escapeStep(
	    const mrpt::math::TPose2D& odometry,
	    const std::vector<mrpt::math::TPoint2D>& near, double& v, double& w);
	/** Near returns (odometry frame) by cell, for safeSpeed */
	std::map<std::pair<long, long>, mrpt::math::TPoint2D> m_nearObstacles;
	void forgetSeenThrough(
	    const mrpt::obs::CObservation2DRangeScan& scan,
	    const mrpt::poses::CPose2D& robot);
	int m_planFailures = 0;  //!< watchdogs in a row that planned nothing
	/** Mode "access" from here, heading on along `heading` (odometry). */
	void accessAgain(double heading);
	void rememberObstacles(
	    const mrpt::obs::CObservation2DRangeScan& scan,
	    const mrpt::math::TPose2D& odometry);
	std::optional<double> m_lastStepTime;
	/** Obstacle points (odometry frame) seen while accessing the GVG. */
	std::vector<mrpt::math::TPoint2D> m_accessMemory;
	double m_accessTurned = 0;  //!< [rad] turned while looking around
	std::optional<double> m_accessLastPhi;
	double m_time = 0;
	/** Long wall directions of the last local GVG's scan (odometry frame,
	 * modulo pi) with their lengths, and those seen at each node's creation:
	 * on a re-visit they give the heading correction to a fraction of a
	 * degree, where the exit bearings give a few degrees. */
	using TWallDirections = std::vector<std::pair<double, double>>;
	TWallDirections m_walls;
	std::map<uint32_t, TWallDirections> m_nodeWalls;
	/** Refines a heading correction (stored = current + delta) with walls,
	 * within +-range of the guess `delta`. */
	double refineHeading(uint32_t node, double delta, double range) const;
	/** Composed before the odometry: re-localisation on known meet-points
	 * (back at a node of the graph, the robot knows where it is, and the
	 * node's exits give its heading). */
	mrpt::math::TPose2D m_correction{0, 0, 0};
	/** The odometry with its heading drift removed with the walls. */
	laser::CWallHeading m_headingCorrection;
	laser::CScanMatcher m_scanMatcher;  //!< the translation drift
	/** The free space seen so far, for the extent of open spaces. */
	COpenSpaceMapper m_openSpaces;
	/** Frontier travel (mode "frontier"): no exit is left but unseen
	 * space is; the robot drives there along free cells, then accesses
	 * the GVG again. */
	std::optional<TFrontierPath> m_frontier;
	size_t m_frontierIndex = 0;
	double m_frontierStart = 0;    //!< [s]
	double m_frontierChecked = 0;  //!< [s] last check it is still one
	int m_frontierReplans = 0;     //!< paths blocked on this trip
	TLeaveRule m_frontierLeave;    //!< the trip's plans leave by this rule
	std::vector<mrpt::math::TPoint2D> m_forgetFrontiers;
	/** Frontiers given up because every path there was blocked: near where
	 * that happened they are forgotten, from elsewhere another way may lead
	 * there (a robot pinned among chairs gave up every frontier of
	 * furniture seed 3 in a row, and later stopped with a quarter of the
	 * floor unseen); after kBlockedTries give-ups, for good. */
	struct TBlockedFrontier
	{
		mrpt::math::TPoint2D frontier, from;
		int tries = 0;
	};
	std::vector<TBlockedFrontier> m_blockedFrontiers;
	/** The frontiers not to choose from `here` (see m_blockedFrontiers). */
	std::vector<mrpt::math::TPoint2D> frontiersToForget(
	    const mrpt::math::TPoint2D& here) const;
	/** Since the last node the robot drove to a frontier: an arrival at a
	 * known node adds no edge (the drive was no GVG path). */
	bool m_frontierTrip = false;
	/** Watchdog: where and when the robot last made progress (moved
	 * kStuckDistance); no progress for kStuckTime and it gives up what it
	 * is doing (the edge or exit) and goes on from a frontier. */
	mrpt::math::TPoint2D m_progressPos;
	double m_progressTime = 0;
	/** Last time a node was reached or new walls were seen, and the wall
	 * cells then (a robot touring a seen room is stuck too). */
	double m_noveltyTime = 0;
	size_t m_noveltyWalls = 0;
	/** The robot has been farther than leave_distance + 1 m from the node
	 * it left: that node is detected again when it comes back. */
	bool m_wentAway = false;
	void checkProgress(const mrpt::math::TPose2D& pose);
	/** `leave`: see frontiers.h. */
	bool startFrontierTravel(
	    const mrpt::math::TPose2D& pose, const TLeaveRule& leave = {});
	/** Frontier mode along m_frontier from its start, with `replansUsed` of
	 * the blocked-path re-plans already used. */
	void beginFrontierMode(int replansUsed);
	/** The end: nothing left to explore (or nothing reachable). */
	void stop();
	/** At the end: an exit of a junction node that the robot left by and
	 * came back through, reaching nothing, is dropped; of two exits of a
	 * node leading the same way into one exit of another node, a pocket
	 * (isSpur()) is dropped. */
	void dropSpurExits();
	/** Whether the seen free space along an exit ends within the node's
	 * clearance + 0.6 m: a pocket of the node's disc, no branch. */
	bool isSpur(uint32_t node, int exit) const;
	/** The bearing near an exit of `node` along which the seen free space
	 * goes on beyond twice its clearance plus 1 m (a corridor), away from
	 * its other exits; nullopt if none. */
	std::optional<double> corridorOf(uint32_t node, int exit) const;
	/** Whether the robot drove (from anywhere) within 1 m of every point
	 * of the corridor corridorOf() finds beyond an exit. */
	bool drivenThrough(uint32_t node, int exit) const;
	/** Whether unseen space (a frontier) lies along an exit's bearing, up
	 * to twice the node's clearance + 3 m. */
	bool frontierBeyond(uint32_t node, int exit) const;
	/** The known node an exit leads straight to through seen free space,
	 * within twice the node's clearance + 3 m, if any. */
	std::optional<uint32_t> nodeBeyond(uint32_t node, int exit) const;
	/** An exit given up with a corridor beyond it, driven into once more
	 * along the seen free space (frontier mode to a point in it). */
	bool startExitRetry(const mrpt::math::TPose2D& pose);
	/** An unexplored exit the graph no longer leads to, driven to over the
	 * seen free space (the nearest, each once): before stop(). */
	bool startExitReturn(
	    const mrpt::math::TPose2D& pose, const TLeaveRule& leave = {});
	/** Frontier mode to `path`'s end, then on along `bearing`: the edge
	 * found starts at `node` through `exit`. */
	void beginRetryTrip(
	    uint32_t node, int exit, double bearing, TFrontierPath path,
	    const std::string& why);
	/** An arrival at a known node where the map has it (no position fix;
	 * the walls still give the heading). */
	void arriveFromMap(uint32_t node, const mrpt::math::TPose2D& pose);
	bool m_retry = false;        //!< the frontier trip is such a retry
	bool m_retryPassed = false;  //!< it passed the exit's node
	double m_retryBearing = 0;   //!< [rad] the corridor's direction
	std::set<std::pair<uint32_t, int>> m_retriedExits;
	std::map<std::pair<uint32_t, int>, int> m_retryTrips;  //!< planToRetry()
	int m_edgeAmnesties = 0;  //!< plans over edges given up (see arrive())
	/** The exit of the retry trip under way and the next node on its way */
	std::optional<std::pair<std::pair<uint32_t, int>, int>> m_retryTrip;
	std::optional<TExplorationPlan> planToRetry(uint32_t here);
	/** The corridor bearing of an exit given up that may be tried again */
	std::optional<double> retryCorridor(uint32_t node, int exit) const;
	void frontierStep(const mrpt::math::TPose2D& pose, double& v, double& w);
	/** `blocked`: given up because every path there was blocked. */
	void endFrontierTravel(const mrpt::math::TPose2D& pose, bool blocked);
	/** The Voronoi vertices of fresh local GVGs within kSightingRange of
	 * the robot, over the whole run (see addSeenJunctions()). */
	std::vector<TJunctionSighting> m_sightings;
	void recordSightings(const mrpt::math::TPose2D& pose);
	/** At the end: the junctions seen often beside a recorded one but
	 * never recorded (see seen_junction_views), each inserted as a node
	 * into the edge through the recorded one's exit towards it; bends seen
	 * as junctions get their third branch back; last, junction nodes
	 * beside one seen far more often are merged into it. */
	void addSeenJunctions();
	void logSeenJunctions(const TSeenJunctionChanges& changes) const;
	/** Stuck away from the node it left (in a pocket of clutter it drove
	 * into): back there over its own trail (gvg/trail.h), then on from the
	 * node. False when the trail leads nowhere near it. */
	bool startWayBack(const mrpt::math::TPose2D& pose);
	void wayBackStep(const mrpt::math::TPose2D& pose, double& v, double& w);
	std::vector<mrpt::math::TPoint2D> m_wayBack;
	size_t m_wayBackIndex = 0;
	double m_wayBackEnd = 0;    //!< [s] the time it is given
	double m_wayBackMoved = 0;  //!< [s] last time it got on along it
	mrpt::math::TPose2D m_odometry{0, 0, 0};
};

}  // namespace gvgmap::gvg
