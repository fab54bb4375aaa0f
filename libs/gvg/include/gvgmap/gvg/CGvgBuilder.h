/* gvgmap: incremental construction of the GVG while a log is read (paper,
 * section 2, main loop "if closest(mp) not reached: track walls, check
 * events; else confirm closest(mp), update graph").
 *
 * For every scan the builder receives the robot's odometry pose and the
 * scan's local GVG (localGvg.h). Then:
 *  1. meet-point observations within max_observation_range are moved to the
 *     odometry frame and associated with meet-point tracks (hypotheses);
 *  2. a track is confirmed once it has min_observations and the robot has
 *     come within confirm_distance of it: "verified as the robot approaches";
 *     tracks the robot leaves behind unconfirmed are rejected;
 *  3. a confirmed meet-point is matched against the graph (re-visit): the
 *     odometry gate grows with the distance travelled since the last
 *     recognised node (drift), the degree and the exit bearings must agree,
 *     and an optional evidence hook (later: visual landmarks) can veto or
 *     favour a candidate; a match adds a loop-closure edge instead of a node;
 *  4. the GVG path the robot followed since the previous meet-point becomes
 *     an edge: polyline (bisector points when the corridor is tracked, else
 *     the robot path), width profile, and the relative pose of the two node
 *     frames with an odometry covariance; exits used are marked explored.
 * Node frames: position = meet-point, yaw = robot heading when confirmed.
 * A re-visited node's frame is re-expressed in the current odometry frame by
 * aligning its exits (rotation drift), which gives the loop-closure edge. */
#pragma once

#include <gvgmap/gvg/TGvgGraph.h>
#include <gvgmap/gvg/localGvg.h>
#include <gvgmap/gvg/seenJunctions.h>
#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/poses/CPose2D.h>

#include <algorithm>
#include <functional>
#include <optional>
#include <vector>

namespace gvgmap::gvg
{
class COpenSpaceMapper;

struct TGvgBuilderOptions : public mrpt::config::CLoadableOptions
{
	/** [m] observations farther from the robot are ignored: the hypothesis
	 * horizon of the paper, "typically about 5 m" (4.0 m: nearer views are more
	 * accurate) */
	double max_observation_range = 4.0;
	/** [m] an observation this close to a track supports it (0.5: the
	 * two T junctions of doors offset across a corridor, 0.6 m apart, are
	 * two tracks) */
	double track_match_distance = 0.5;
	/** [m] a local meet-point merged from two Voronoi vertices this far
	 * apart or farther (TLocalMeetPoint::vertices) is observed as two
	 * junctions, each with the branches nearer to it and the way to the
	 * other: offset doors (0.4; 0: off) */
	double offset_pair_separation = 0.4;
	uint32_t min_observations = 3;  //!< to confirm a track (3)
	/** [m] confirmed when the robot has come this close (2.0), and has
	 * seen it twice from within near_distance or goes away from it */
	double confirm_distance = 2.0;
	/** [m] an exit of a junction track is closed when, in the seen space
	 * (setSeenSpace()), every ray within +-30 deg of it meets an occupied
	 * cell within the track's clearance + this: a branch into an
	 * obstacle's shadow or a niche, seen open from afar. A track left with
	 * fewer than three open exits is no junction: not confirmed, and no
	 * junction that a dead end would lie inside. At the end of the log
	 * (finish()) a junction's exits that no edge left by and that the walls
	 * of the whole log close are dropped (1.0; 0: off) */
	double closed_exit_reach = 1.0;
	/** [m] views nearer than this give the position once there are two:
	 * far views of a junction are biased by what is out of sight (2.5;
	 * 0: off, confirmed on coming within confirm_distance) */
	double near_distance = 2.5;
	/** [m] > 0: a dead end (a closed end of the local GVG) becomes a node
	 * once the robot has come this close to it, i.e. drove to the end
	 * (passing by, the end of a side branch is a room or a door niche),
	 * and no way beyond it was seen open (setSeenSpace()). It is a leaf of
	 * the node the robot came from. 0: no dead-end nodes (0.8) */
	double dead_end_distance = 0.8;
	/** [m] a known dead end is re-visited from a node other than the one
	 * it hangs from only when nearer than this: rooms' ends look alike
	 * (0.5) */
	double dead_end_revisit_distance = 0.5;
	/** [m] unconfirmed tracks are dropped once the robot is this far past
	 * them (4.0) */
	double reject_distance = 4.0;
	/** [m] base re-visit gate: true re-visits of SENA and CARMEN Intel lie
	 * up to 0.9 and 1.2 m from the node, a wide junction is seen from
	 * different sides (1.25) */
	double revisit_gate = 1.25;
	/** [m] a known meet-point nearer than this (odometry frame) is the same
	 * place, whatever the degree and exits seen now (1.0) */
	double same_place_distance = 1.0;
	/** [m/m] gate growth per metre travelled since the last recognised
	 * node: drift of the scan-matched, wall-corrected odometry (0.0025; the
	 * simulator's whole-building recordings drift 0.4 m in 240 m); a
	 * wider gate lets neighbouring look-alike junctions of a corridor be
	 * taken for each other */
	double revisit_gate_per_m = 0.0025;
	/** [m] cap of the gate (1.75) */
	double revisit_gate_max = 1.75;
	/** [deg] exit bearings agreeing within this match (30) */
	double exit_match_deg = 30;
	/** [deg] largest rotation drift searched when aligning exits; the
	 * search is also bounded by 3 sigma of the odometry yaw model (45) */
	double max_rotation_drift_deg = 45;
	/** Whether a re-visit also corrects the heading by the rotation that
	 * aligns the seen exits with the known ones (false). Exit bearings are
	 * good to a few degrees only, and every edge after the re-visit is
	 * expressed in the rotated frame: on gvgmap-explore's recordings of
	 * whole buildings the layout bent by them (README, Results). The
	 * walls correct the heading better ([heading_correction]); turn it on
	 * for odometry that drifts with no walls to hold it. */
	bool revisit_exit_rotation = false;
	/** [deg] an exit ahead of the arrival direction within this is
	 * "straight on" for the meet-point type (40) */
	double straight_tolerance_deg = 40;
	/** [m] meet-points with more clearance are open spaces (2.0) */
	double open_space_clearance = 2.0;
	/** [m] odometry jumps beyond this split the path (no edge across) (2.0) */
	double max_odometry_jump = 2.0;
	/** odometry noise: sigma_xy = a + b * distance (0.05, 0.05 / m) */
	double odo_sigma_xy = 0.05, odo_sigma_xy_per_m = 0.05;
	/** odometry noise: sigma_yaw = a + b * distance [rad, rad/m] */
	double odo_sigma_yaw = 0.02, odo_sigma_yaw_per_m = 0.005;
	/** [m] sigma of a meet-point position estimate, added for both ends of
	 * an edge (0.3) */
	double node_position_sigma = 0.3;
	/** [deg] sigma of a re-visited node's heading (from exits) (10) */
	double revisit_yaw_sigma_deg = 10;
	/** [m] polyline points are kept every this much travel (0.2) */
	double polyline_step = 0.2;
	/** At the end of the log, a junction of the local GVGs seen at least
	 * this often (within 2.5 m of the robot) but not recorded, 0.5 m to
	 * same_place_distance + 0.3 m from a recorded one and seen half as
	 * often as it, becomes a node (seenJunctions.h). 0 (default): off; 5
	 * (the explorer's) gives CARMEN Intel P / R 0.72 / 0.67 -> 0.72 / 0.71
	 * but Freiburg 079 0.68 / 0.80 -> 0.65 / 0.82: without the explorer's
	 * seen-space test, a branch into unseen space is not told apart */
	int seen_junction_views = 0;

	void loadFromConfigFile(
	    const mrpt::config::CConfigFileBase& c,
	    const std::string& section) override;
	void saveToConfigFile(
	    mrpt::config::CConfigFileBase& c,
	    const std::string& section) const override;
};

/** What one scan brings to the builder. */
struct TBuilderInput
{
	double timestamp = 0;                 //!< [s]
	mrpt::poses::CPose2D odometry;        //!< robot pose, odometry frame
	const TLocalGvg* localGvg = nullptr;  //!< robot frame
	/** GVG edge estimate from the wall tracker (robot frame), if valid */
	const laser::TCorridorEstimate* corridor = nullptr;
	std::optional<mrpt::math::TPose2D> truth;  //!< ground-truth robot pose
};

class CGvgBuilder
{
public:
	explicit CGvgBuilder(const TGvgBuilderOptions& o = {}) : m_opts(o) {}

	/** Evidence hook for re-visits (later: visual landmarks): returns a
	 * score added to the geometric one (>= 0 favours, -inf vetoes). */
	using TRevisitEvidence =
	    std::function<double(const TMeetPoint& seen, const TMeetPoint& known)>;
	void setRevisitEvidence(TRevisitEvidence f) { m_evidence = std::move(f); }
	/** The free space seen so far (may be null): a dead end becomes a node
	 * only if no way beyond it was seen open
	 * (COpenSpaceMapper::enclosedDeadEnd()). Not owned. */
	void setSeenSpace(const COpenSpaceMapper* s) { m_seenSpace = s; }

	void processScan(const TBuilderInput& in);
	/** At the end of the log: the junctions seen beside recorded ones but
	 * never recorded become nodes (see seen_junction_views), and the
	 * junctions' unexplored exits the seen walls close are dropped (see
	 * closed_exit_reach). */
	void finish();
	/** Breaks the path (odometry jump, gap in the log): no edge across. */
	void breakPath();

	const TGvgGraph& graph() const { return m_graph; }
	/** Ids of the nodes confirmed or re-visited by the last processScan(). */
	const std::vector<uint32_t>& lastConfirmed() const
	{
		return m_lastConfirmed;
	}
	/** Number of meet-point tracks currently pending (hypotheses). */
	size_t pendingTracks() const { return m_tracks.size(); }
	size_t rejectedTracks() const { return m_rejected; }
	size_t revisits() const { return m_revisits; }
	/** Pose of the current anchor node frame in the odometry frame and its
	 * id (-1 before the first node): used to place scans on the map. */
	int anchorNode() const { return m_lastNode; }
	const mrpt::poses::CPose2D& anchorFrame() const { return m_lastNodeFrame; }

private:
	struct TExitVotes
	{
		double bearing;  // odometry frame
		double votes;
		double openVotes;
	};
	struct TTrack
	{
		mrpt::math::TPoint2D sum;
		double weight = 0;
		uint32_t count = 0;
		double clearanceSum = 0;
		std::vector<TExitVotes> exits;
		double minRobotDist = 1e9;
		double lastSeenTravel = 0;  // odometer when last observed
		double firstSeen = 0;
		int node = -1;                 // graph node once confirmed
		bool deadEnd = false;          // a track of dead-end views
		mrpt::math::TPoint2D nearSum;  // of the views within near_distance
		uint32_t nearCount = 0;
		/** Bearing of the exit with the most votes; exits not empty. */
		double mostSeenExit() const
		{
			return std::max_element(
			           exits.begin(), exits.end(),
			           [](const auto& a, const auto& b)
			           { return a.votes < b.votes; })
			    ->bearing;
		}
		mrpt::math::TPoint2D position() const
		{
			return nearCount >= 2 ? nearSum * (1.0 / nearCount)
			                      : sum * (1.0 / weight);
		}
	};

	void observe(const TBuilderInput& in);
	/** One view of a meet-point (robot frame) into the tracks. */
	void observeMeetPoint(
	    const TLocalMeetPoint& mp, const TBuilderInput& in, bool deadEnd);
	void confirm(TTrack& t, const TBuilderInput& in);
	/** Whether an edge joins nodes a and b. */
	bool adjacent(uint32_t a, int b) const;
	/** Whether no way beyond a dead-end track was seen open (true without
	 * a seen space). */
	bool enclosed(const TTrack& t) const;
	/** Whether a dead-end track lies inside the clearance disc of a
	 * junction (node or track seen min_observations times): part of its
	 * open space, a door niche beside it. */
	bool insideJunction(const TTrack& t) const;
	std::vector<double> exitBearingsOf(const TTrack& t) const;
	/** Whether fewer than three of the track's exits are left open by the
	 * seen walls (closed_exit_reach; false without a seen space). */
	bool closedJunction(const TTrack& t) const;
	/** finish(): drops the exits of junction nodes that the robot never
	 * drove through and that the walls seen in the whole log close (a
	 * niche or a shadow confirmed from a partial view); a node left with
	 * two exits is a bend, with one a dead end. */
	void dropClosedExits();
	/** Sets a node's degree and type from its exits. */
	void retype(TMeetPoint& n) const;
	laser::TMeetPointType classify(
	    const std::vector<double>& exits, double arrivalHeading,
	    double clearance) const;
	/** Best rotation aligning `seen` exits onto `known` ones; score = number
	 * of matched exits. */
	double alignExits(
	    const std::vector<double>& seen, const std::vector<double>& known,
	    int& matched) const;
	std::vector<mrpt::math::TPoint2D> trimmedPath(
	    const mrpt::math::TPoint2D& to) const;
	void closeEdge(
	    uint32_t to, const mrpt::poses::CPose2D& toFrame, bool revisit);
	void markExit(TMeetPoint& n, double bearing, int32_t edge);

	TGvgBuilderOptions m_opts;
	TRevisitEvidence m_evidence;
	const COpenSpaceMapper* m_seenSpace = nullptr;
	TGvgGraph m_graph;
	std::vector<TTrack> m_tracks;
	std::vector<TJunctionSighting> m_sightings;  //!< see finish()
	std::vector<uint32_t> m_lastConfirmed;
	size_t m_rejected = 0, m_revisits = 0;

	// Path since the last node.
	int m_lastNode = -1;
	mrpt::poses::CPose2D m_lastNodeFrame;      // its frame, odometry frame
	std::vector<mrpt::math::TPoint2D> m_path;  // odometry frame
	std::vector<double> m_widths;
	double m_odometer = 0;  // total travelled distance
	double m_travelSinceNode = 0;
	double m_travelSinceAnchor = 0;  // since the last recognised node
	std::optional<mrpt::poses::CPose2D> m_prevOdo;
};

}  // namespace gvgmap::gvg
