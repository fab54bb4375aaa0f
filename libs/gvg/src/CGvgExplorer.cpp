// CGvgExplorer: options, the control law and the per-scan loop (step,
// control). Meet-points are in CGvgExplorer_nodes.cpp, looking round in
// CGvgExplorer_look.cpp, trips in CGvgExplorer_trips.cpp, safety in
// CGvgExplorer_safety.cpp.
#include <gvgmap/gvg/CGvgExplorer.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/exceptions.h>
#include <mrpt/math/wrap2pi.h>
#include <mrpt/poses/CPose2D.h>
#include "explorerInternals.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gvgmap::gvg
{
using mrpt::math::TPoint2D;
using mrpt::math::TPose2D;
using mrpt::math::wrapToPi;
using namespace explorer_detail;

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
	MRPT_LOAD_CONFIG_VAR(seen_junction_views, int, c, s);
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
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    seen_junction_views,
	    "views making a junction seen beside a recorded one a node (0: off)");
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
	if (m_mode != "frontier" && m_mode != "way_back" &&
	    m_centreUntil < in.time - kCentreTime)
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
	if (m_mode == "way_back")
	{
		wayBackStep(pose, v, w);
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
		recordSightings(pose);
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
		if (deadEnd && !m_openSpaces.enclosedDeadEnd(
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
		// robot (the GVG may go on round a door leaf). Look round first, at
		// every such end: the look at an end the GVG went on to cannot send
		// the robot on again (one end seen from the other would go on to the
		// first), but can find the junction where the way in meets the room's
		// axis. (Once per edge before: the flag, left set until the robot
		// left a node, also kept it from looking round at the next room.)
		if (ready && m_candidate->deadEnd &&
		    m_candidate->clearance >= kLookClearance)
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
				m_droppedJunctions.push_back(m_candidate->position);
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
