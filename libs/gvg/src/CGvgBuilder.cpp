#include <gvgmap/gvg/CGvgBuilder.h>
#include <gvgmap/gvg/openSpaces.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/exceptions.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace gvgmap::gvg
{
using mrpt::math::TPoint2D;
using mrpt::poses::CPose2D;

void TGvgBuilderOptions::loadFromConfigFile(
    const mrpt::config::CConfigFileBase& c, const std::string& s)
{
	MRPT_LOAD_CONFIG_VAR(max_observation_range, double, c, s);
	MRPT_LOAD_CONFIG_VAR(track_match_distance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(offset_pair_separation, double, c, s);
	MRPT_LOAD_CONFIG_VAR(min_observations, uint64_t, c, s);
	MRPT_LOAD_CONFIG_VAR(confirm_distance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(closed_exit_reach, double, c, s);
	MRPT_LOAD_CONFIG_VAR(near_distance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(dead_end_distance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(dead_end_revisit_distance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(reject_distance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(revisit_gate, double, c, s);
	MRPT_LOAD_CONFIG_VAR(revisit_gate_per_m, double, c, s);
	MRPT_LOAD_CONFIG_VAR(same_place_distance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(seen_junction_views, int, c, s);
	MRPT_LOAD_CONFIG_VAR(revisit_gate_max, double, c, s);
	MRPT_LOAD_CONFIG_VAR(exit_match_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(max_rotation_drift_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(revisit_exit_rotation, bool, c, s);
	MRPT_LOAD_CONFIG_VAR(straight_tolerance_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(open_space_clearance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(max_odometry_jump, double, c, s);
	MRPT_LOAD_CONFIG_VAR(odo_sigma_xy, double, c, s);
	MRPT_LOAD_CONFIG_VAR(odo_sigma_xy_per_m, double, c, s);
	MRPT_LOAD_CONFIG_VAR(odo_sigma_yaw, double, c, s);
	MRPT_LOAD_CONFIG_VAR(odo_sigma_yaw_per_m, double, c, s);
	MRPT_LOAD_CONFIG_VAR(polyline_step, double, c, s);
	MRPT_LOAD_CONFIG_VAR(node_position_sigma, double, c, s);
	MRPT_LOAD_CONFIG_VAR(revisit_yaw_sigma_deg, double, c, s);
	ASSERT_GT_(max_observation_range, 0.0);
	ASSERT_GT_(track_match_distance, 0.0);
	ASSERT_GE_(min_observations, 1U);
	ASSERT_GT_(revisit_gate, 0.0);
	ASSERT_GT_(polyline_step, 0.0);
	ASSERT_GT_(odo_sigma_xy, 0.0);
	ASSERT_GT_(odo_sigma_yaw, 0.0);
}

void TGvgBuilderOptions::saveToConfigFile(
    mrpt::config::CConfigFileBase& c, const std::string& s) const
{
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    max_observation_range, "[m] meet-point hypothesis horizon");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    track_match_distance, "[m] observation-to-track association");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    offset_pair_separation,
	    "[m] merged vertices this far apart: two junctions (0: off)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    min_observations, "scans supporting a meet-point before confirmation");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    confirm_distance,
	    "[m] robot must come this close to confirm (and see it near or go "
	    "away)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    closed_exit_reach,
	    "[m] an exit every ray of which (+-30 deg) meets seen walls within "
	    "the clearance + this is closed; a junction needs 3 open exits, and "
	    "at the end of the log closed exits no edge took are dropped (0: "
	    "off)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    near_distance, "[m] views this near give the position (two or more)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    dead_end_distance,
	    "[m] a dead end is a node once the robot came this close (0: none)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    dead_end_revisit_distance,
	    "[m] a dead end nearer is re-visited even from another node than its "
	    "own");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    reject_distance, "[m] unconfirmed tracks this far behind are rejected");
	MRPT_SAVE_CONFIG_VAR_COMMENT(revisit_gate, "[m] base re-visit gate");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    same_place_distance, "[m] nearer known meet-points are the same place");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    seen_junction_views,
	    "views making a junction seen beside a recorded one a node (0: off)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    revisit_gate_per_m, "[m/m] gate growth with travel (drift)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(revisit_gate_max, "[m] gate cap");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    exit_match_deg, "[deg] exit bearing agreement");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    max_rotation_drift_deg, "[deg] rotation drift searched on re-visits");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    revisit_exit_rotation,
	    "a re-visit also corrects the heading by the exits' alignment (false: "
	    "the walls correct it)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    straight_tolerance_deg, "[deg] 'straight on' tolerance for types");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    open_space_clearance, "[m] clearance of open spaces");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    max_odometry_jump, "[m] larger jumps break the path");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    odo_sigma_xy, "[m] odometry sigma, constant part");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    odo_sigma_xy_per_m, "[m/m] odometry sigma per metre");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    odo_sigma_yaw, "[rad] odometry yaw sigma, constant part");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    odo_sigma_yaw_per_m, "[rad/m] odometry yaw sigma per metre");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    node_position_sigma, "[m] sigma of a meet-point position estimate");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    revisit_yaw_sigma_deg, "[deg] sigma of a re-visited node heading");
	MRPT_SAVE_CONFIG_VAR_COMMENT(polyline_step, "[m] edge polyline sampling");
}

namespace
{
double angDiff(double a, double b)
{
	return std::remainder(a - b, 2 * M_PI);
}
constexpr double kDeg = M_PI / 180;
// [m] farther than its closest approach: the robot is going away
constexpr double kLeavingMargin = 0.2;
// [m] Voronoi vertices this near the robot are kept for finish(): nearer
// views are more accurate (the explorer's range)
constexpr double kSightingRange = 2.5;
// Half the fan of rays that must all meet a wall for an exit to be closed.
constexpr double kClosedExitHalfFan = 30 * kDeg;
}  // namespace

void CGvgBuilder::breakPath()
{
	m_lastNode = -1;
	m_path.clear();
	m_widths.clear();
	m_travelSinceNode = 0;
}

void CGvgBuilder::processScan(const TBuilderInput& in)
{
	m_lastConfirmed.clear();
	if (m_prevOdo)
	{
		const double step =
		    (in.odometry.translation() - m_prevOdo->translation()).norm();
		if (step > m_opts.max_odometry_jump)
		{
			breakPath();
			m_tracks.clear();
		}
		else
		{
			m_odometer += step;
			m_travelSinceNode += step;
			m_travelSinceAnchor += step;
		}
	}
	m_prevOdo = in.odometry;

	// The GVG point of this scan: the robot projected on the bisector when
	// the corridor is tracked, else the robot itself.
	TPoint2D gvgPoint = in.odometry.translation();
	// Only when both walls were measured in this scan and the robot is
	// between them: a predicted-only estimate may be stale.
	const auto* c = in.corridor;
	if (c && c->valid && c->wall1 >= 0 && c->wall2 >= 0 &&
	    std::abs(c->offset) < c->width / 2)
	{
		const double h = in.corridor->heading, d = in.corridor->offset;
		// Bisector point nearest to the robot, robot frame: offset d to the
		// left of it means the bisector is d to the right, normal to h.
		const TPoint2D local(d * std::sin(h), -d * std::cos(h));
		in.odometry.composePoint(local.x, local.y, gvgPoint.x, gvgPoint.y);
		m_widths.push_back(in.corridor->width);
	}
	if (m_path.empty() ||
	    (gvgPoint - m_path.back()).norm() >= m_opts.polyline_step)
		m_path.push_back(gvgPoint);

	observe(in);
}

void CGvgBuilder::finish()
{
	TSeenJunctionParams p;
	p.views = m_opts.seen_junction_views;
	p.maxDistance = m_opts.same_place_distance + p.cluster;
	// No seen-space grid here to tell a bend's branch from a pocket.
	p.restoreBends = false;
	addSeenJunctions(
	    m_graph, m_sightings, p, {}, {}, [this](TMeetPoint& n) { retype(n); });
	dropClosedExits();
}

void CGvgBuilder::retype(TMeetPoint& n) const
{
	std::vector<double> bearings;
	for (const auto& e : n.exits)
		bearings.push_back(e.bearing);
	n.degree = static_cast<uint32_t>(n.exits.size());
	n.type = classify(bearings, n.pose.phi, n.clearance);
}

void CGvgBuilder::dropClosedExits()
{
	if (!m_seenSpace || m_opts.closed_exit_reach <= 0)
		return;
	for (auto& n : m_graph.nodes)
	{
		if (n.exits.size() < 3)
			continue;
		const double reach = n.clearance + m_opts.closed_exit_reach;
		const auto closed = [&](const TExit& e)
		{
			return !e.explored && e.edge < 0 &&
			       m_seenSpace->closedWay(
			           {n.pose.x, n.pose.y}, e.bearing, kClosedExitHalfFan,
			           reach);
		};
		const auto end = std::remove_if(n.exits.begin(), n.exits.end(), closed);
		if (end == n.exits.end())
			continue;
		n.exits.erase(end, n.exits.end());
		retype(n);
	}
}

void CGvgBuilder::observeMeetPoint(
    const TLocalMeetPoint& mp, const TBuilderInput& in, bool deadEnd)
{
	if (mp.position.norm() > m_opts.max_observation_range)
		return;
	TPoint2D p;
	in.odometry.composePoint(mp.position.x, mp.position.y, p.x, p.y);
	TTrack* best = nullptr;
	double bestD = m_opts.track_match_distance;
	for (auto& t : m_tracks)
	{
		if (t.deadEnd != deadEnd)
			continue;
		const double d = (t.position() - p).norm();
		if (d < bestD)
		{
			bestD = d;
			best = &t;
		}
	}
	if (!best)
	{
		m_tracks.emplace_back();
		best = &m_tracks.back();
		best->firstSeen = in.timestamp;
		best->deadEnd = deadEnd;
	}
	// Nearer views of a meet-point are more accurate.
	const double w = 1.0 / (0.5 + mp.position.norm());
	best->sum = best->sum + p * w;
	best->weight += w;
	best->count++;
	best->clearanceSum += mp.clearance;
	best->lastSeenTravel = m_odometer;
	if (mp.position.norm() < m_opts.near_distance)
	{
		best->nearSum = best->nearSum + p;
		best->nearCount++;
	}
	for (size_t k = 0; k < mp.exitBearings.size(); k++)
	{
		const double b =
		    mrpt::math::wrapToPi(mp.exitBearings[k] + in.odometry.phi());
		TExitVotes* ev = nullptr;
		for (auto& e : best->exits)
			if (std::abs(angDiff(e.bearing, b)) < m_opts.exit_match_deg * kDeg)
				ev = &e;
		if (!ev)
		{
			best->exits.push_back({b, 0, 0});
			ev = &best->exits.back();
		}
		// Running circular mean of the bearing.
		ev->bearing = mrpt::math::wrapToPi(
		    ev->bearing + angDiff(b, ev->bearing) / (ev->votes + 1));
		ev->votes += 1;
		ev->openVotes += mp.exitOpen[k] ? 1 : 0;
	}
}

void CGvgBuilder::observe(const TBuilderInput& in)
{
	const TPoint2D robot = in.odometry.translation();
	if (in.localGvg && m_opts.seen_junction_views > 0)
		addSightings(
		    m_sightings, *in.localGvg, in.odometry.asTPose(), kSightingRange,
		    in.timestamp);
	if (in.localGvg)
		for (const auto& mp : in.localGvg->meetPoints)
		{
			if (!isOffsetPair(mp, m_opts.offset_pair_separation))
				observeMeetPoint(mp, in, false);
			else
				for (const auto& half : splitOffsetPair(mp))
					observeMeetPoint(half, in, false);
		}
	if (in.localGvg && m_opts.dead_end_distance > 0)
		for (const auto& mp : in.localGvg->deadEnds)
			observeMeetPoint(mp, in, true);
	// Confirm, reject.
	for (size_t i = 0; i < m_tracks.size();)
	{
		auto& t = m_tracks[i];
		const double dist = (t.position() - robot).norm();
		if (dist < t.minRobotDist)
		{
			t.minRobotDist = dist;
		}
		// Near views give the position: wait for two, unless the robot
		// goes away without them (a junction of a wide hall).
		const bool placed = m_opts.near_distance <= 0 || t.nearCount >= 2 ||
		                    dist > t.minRobotDist + kLeavingMargin;
		// A dead end only once the robot drove to it, and walls close it; a
		// junction only if the seen walls leave three ways out. Checked
		// last: they query the seen space.
		const auto shapeHolds = [&]
		{
			if (!t.deadEnd)
				return !closedJunction(t);
			return t.minRobotDist <= m_opts.dead_end_distance && enclosed(t) &&
			       !insideJunction(t);
		};
		if (t.node < 0 && t.count >= m_opts.min_observations &&
		    dist <= m_opts.confirm_distance && placed && shapeHolds())
			confirm(t, in);
		// Confirmed tracks stay while seen: later views of the same
		// meet-point must not spawn a new one.
		if (m_odometer - t.lastSeenTravel > m_opts.reject_distance)
		{
			if (t.node < 0)
				m_rejected++;
			m_tracks.erase(m_tracks.begin() + i);
			continue;
		}
		i++;
	}
}

std::vector<double> CGvgBuilder::exitBearingsOf(const TTrack& t) const
{
	// An exit seen in at least a third of the views (and twice) is real.
	std::vector<double> out;
	const double minVotes = std::max(2.0, t.count / 3.0);
	for (const auto& e : t.exits)
		if (e.votes >= minVotes)
			out.push_back(e.bearing);
	return out;
}

laser::TMeetPointType CGvgBuilder::classify(
    const std::vector<double>& exits, double arrival, double clearance) const
{
	using T = laser::TMeetPointType;
	if (clearance >= m_opts.open_space_clearance)
		return T::OpenSpace;
	if (exits.size() <= 1)
		return T::DeadEnd;
	if (exits.size() >= 4)
		return T::Crossing;
	if (exits.size() == 2)
		return angDiff(exits[1], exits[0]) > 0 ? T::TurnLeft : T::TurnRight;
	// Degree 3: drop the exit we came from (the one pointing back).
	size_t back = 0;
	for (size_t k = 1; k < exits.size(); k++)
		if (std::abs(angDiff(exits[k], arrival + M_PI)) <
		    std::abs(angDiff(exits[back], arrival + M_PI)))
			back = k;
	bool ahead = false, left = false, right = false;
	for (size_t k = 0; k < exits.size(); k++)
	{
		if (k == back)
			continue;
		const double rel = angDiff(exits[k], arrival);
		if (std::abs(rel) < m_opts.straight_tolerance_deg * kDeg)
			ahead = true;
		else if (rel > 0)
			left = true;
		else
			right = true;
	}
	if (ahead && left)
		return T::TJunctionLeft;
	if (ahead && right)
		return T::TJunctionRight;
	if (left && right)
		return T::TJunctionEnd;
	return T::Unknown;
}

double CGvgBuilder::alignExits(
    const std::vector<double>& seen, const std::vector<double>& known,
    int& matched) const
{
	matched = 0;
	// Heading drift the odometry can have accumulated since the last
	// recognised node (3 sigma), capped.
	const double maxDrift = std::min(
	    m_opts.max_rotation_drift_deg * kDeg,
	    3 * (m_opts.odo_sigma_yaw +
	         m_opts.odo_sigma_yaw_per_m * m_travelSinceAnchor));
	double bestRot = 0;
	const double tol = m_opts.exit_match_deg * kDeg;
	// Candidate rotations: every pairing of a seen and a known exit.
	for (double s : seen)
		for (double k : known)
		{
			const double rot = angDiff(k, s);
			if (std::abs(rot) > maxDrift)
				continue;
			// Exits matched under this rotation, and their mean residual.
			int m = 0;
			double sum = 0;
			for (double s2 : seen)
			{
				double bestAbs = 1e9, best = 0;
				for (double k2 : known)
				{
					const double r = angDiff(k2, s2 + rot);
					if (std::abs(r) < bestAbs)
					{
						bestAbs = std::abs(r);
						best = r;
					}
				}
				if (bestAbs < tol)
				{
					m++;
					sum += best;
				}
			}
			// Ties go to the smallest rotation: a symmetric meet-point (a
			// crossing) matches every quarter turn, odometry drift is small.
			const double refined = rot + (m > 0 ? sum / m : 0);
			if (m > matched ||
			    (m == matched && std::abs(refined) < std::abs(bestRot) - 1e-6))
			{
				matched = m;
				bestRot = refined;
			}
		}
	return bestRot;
}

void CGvgBuilder::markExit(TMeetPoint& n, double bearing, int32_t edge)
{
	if (n.exits.empty())
		return;
	size_t best = 0;
	for (size_t k = 1; k < n.exits.size(); k++)
		if (std::abs(angDiff(n.exits[k].bearing, bearing)) <
		    std::abs(angDiff(n.exits[best].bearing, bearing)))
			best = k;
	if (std::abs(angDiff(n.exits[best].bearing, bearing)) > 70 * kDeg)
		return;
	n.exits[best].explored = true;
	if (n.exits[best].edge < 0)
		n.exits[best].edge = edge;
}

bool CGvgBuilder::closedJunction(const TTrack& t) const
{
	if (!m_seenSpace || m_opts.closed_exit_reach <= 0)
		return false;
	auto exits = exitBearingsOf(t);
	const double reach = t.clearanceSum / t.count + m_opts.closed_exit_reach;
	exits.erase(
	    std::remove_if(
	        exits.begin(), exits.end(),
	        [&](double b) {
		        return m_seenSpace->closedWay(
		            t.position(), b, kClosedExitHalfFan, reach);
	        }),
	    exits.end());
	return exits.size() < 3;
}

bool CGvgBuilder::enclosed(const TTrack& t) const
{
	if (!m_seenSpace || t.exits.empty())
		return true;
	return m_seenSpace->enclosedDeadEnd(
	    t.position(), t.clearanceSum / t.count, t.mostSeenExit());
}

bool CGvgBuilder::insideJunction(const TTrack& t) const
{
	const TPoint2D p = t.position();
	for (const auto& n : m_graph.nodes)
		if (n.degree >= 2 &&
		    std::hypot(n.pose.x - p.x, n.pose.y - p.y) < n.clearance)
			return true;
	for (const auto& o : m_tracks)
		if (!o.deadEnd && o.count >= m_opts.min_observations &&
		    (o.position() - p).norm() < o.clearanceSum / o.count &&
		    !closedJunction(o))
			return true;
	return false;
}

bool CGvgBuilder::adjacent(uint32_t a, int b) const
{
	for (const auto& e : m_graph.edges)
		if ((e.from == a && static_cast<int>(e.to) == b) ||
		    (e.to == a && static_cast<int>(e.from) == b))
			return true;
	return false;
}

void CGvgBuilder::confirm(TTrack& t, const TBuilderInput& in)
{
	TMeetPoint seen;
	const TPoint2D pos = t.position();
	auto exits = exitBearingsOf(t);
	if (t.deadEnd && exits.size() != 1 && !t.exits.empty())
	{
		// A dead end has one way out: the most seen.
		exits = {t.mostSeenExit()};
	}
	seen.degree = static_cast<uint32_t>(exits.size());
	seen.clearance = t.clearanceSum / t.count;
	seen.pose = {pos.x, pos.y, in.odometry.phi()};
	seen.observations = t.count;
	seen.firstSeen = t.firstSeen;
	for (double b : exits)
		seen.exits.push_back({b, false, -1});
	// Arrival heading: from the previous node when there is one.
	double arrival = in.odometry.phi();
	if (!m_path.empty() && m_path.size() >= 2)
	{
		const TPoint2D from =
		    m_path.size() > 5 ? m_path[m_path.size() - 6] : m_path.front();
		if ((pos - from).norm() > 0.5)
			arrival = std::atan2(pos.y - from.y, pos.x - from.x);
	}
	seen.type = classify(exits, arrival, seen.clearance);

	// Re-visit? Odometry gate + degree + exits + optional evidence.
	const double gate = std::min(
	    m_opts.revisit_gate_max,
	    m_opts.revisit_gate + m_opts.revisit_gate_per_m * m_travelSinceAnchor);
	int bestNode = -1;
	double bestScore = -std::numeric_limits<double>::infinity();
	double bestRot = 0;
	for (const auto& n : m_graph.nodes)
	{
		const double d = std::hypot(n.pose.x - pos.x, n.pose.y - pos.y);
		if (d > gate)
			continue;
		// Nearer than same_place_distance it is the same place whatever
		// the local views say (two meet-points cannot be that close).
		// A dead end and a junction are never one place (a door niche's end
		// lies within a metre of the corridor's junction at its door).
		if ((n.degree <= 1) != (seen.degree <= 1))
			continue;
		// A dead end is reached from its own node: another one as far
		// is a look-alike (rooms' ends).
		if (n.degree <= 1 && d >= m_opts.dead_end_revisit_distance &&
		    !adjacent(n.id, m_lastNode))
			continue;
		const bool samePlace = d < m_opts.same_place_distance;
		if (!samePlace && std::abs(int(n.degree) - int(seen.degree)) > 1)
			continue;
		std::vector<double> known;
		for (const auto& e : n.exits)
			known.push_back(e.bearing);
		int matched = 0;
		// One exit tells little of the rotation drift (its bearing at a
		// room's end swings with the view): a dead end keeps the odometry's.
		double rot = alignExits(exits, known, matched);
		if (seen.degree <= 1)
			rot = 0;
		const int needed =
		    std::max(1, int(std::min(exits.size(), known.size())) - 1);
		if (!samePlace && matched < needed)
			continue;
		double score = -d / gate + 0.3 * matched -
		               0.3 * std::abs(int(n.degree) - int(seen.degree));
		if (m_evidence)
			score += m_evidence(seen, n);
		if (score > bestScore)
		{
			bestScore = score;
			bestNode = static_cast<int>(n.id);
			bestRot = rot;
		}
	}

	uint32_t id;
	CPose2D frame;  // the node's frame in the current odometry frame
	bool revisit = false;
	const bool known = bestNode >= 0 && std::isfinite(bestScore);
	if (known)
	{
		auto& n = m_graph.nodes[bestNode];
		id = n.id;
		if (bestNode != m_lastNode)
			n.visits++;
		n.observations += t.count;
		// Rotation drift: the known exits are rotated by bestRot w.r.t. the
		// seen ones, so the node's old frame appears rotated by -bestRot.
		if (!m_opts.revisit_exit_rotation)
			bestRot = 0;
		frame = CPose2D(pos.x, pos.y, n.pose.phi - bestRot);
		revisit = bestNode != m_lastNode;
		if (revisit)
			m_revisits++;
	}
	else
	{
		id = static_cast<uint32_t>(m_graph.nodes.size());
		seen.id = id;
		seen.visits = 1;
		seen.mapPose = seen.pose;
		m_graph.nodes.push_back(seen);
		frame = CPose2D(seen.pose);
	}
	if (in.truth)
	{
		// Place the truth with the robot-relative offset at confirmation.
		const CPose2D rel = CPose2D(pos.x, pos.y, 0) - in.odometry;
		const CPose2D tr = CPose2D(*in.truth) + rel;
		auto& n = m_graph.nodes[id];
		if (!n.hasTruth)
		{
			n.truthPose = {tr.x(), tr.y(), 0};
			n.hasTruth = true;
		}
	}
	// A dead end is a leaf of the node the robot came from: the path goes
	// on from that node, which the robot drives back to (a dead end's
	// position swings with the view: edges through it would bend the
	// layout).
	if (seen.degree <= 1 && m_lastNode >= 0 &&
	    static_cast<uint32_t>(m_lastNode) != id)
	{
		if (!known)
			closeEdge(id, frame, false);
		t.node = static_cast<int>(id);
		m_lastConfirmed.push_back(id);
		return;
	}
	if (m_lastNode >= 0 && static_cast<uint32_t>(m_lastNode) != id)
		closeEdge(id, frame, revisit);
	else if (m_lastNode < 0 || static_cast<uint32_t>(m_lastNode) != id)
	{
		// First node after a start or a break: mark the exit we came by.
		if (m_path.size() >= 2)
		{
			const TPoint2D from = m_path.front();
			markExit(
			    m_graph.nodes[id], std::atan2(from.y - pos.y, from.x - pos.x),
			    -1);
		}
	}
	t.node = static_cast<int>(id);
	if (m_lastNode == static_cast<int>(id))
		return;  // still the same place
	m_lastNode = static_cast<int>(id);
	m_lastNodeFrame = frame;
	m_path.assign(1, pos);
	m_widths.clear();
	m_travelSinceNode = 0;
	if (revisit)
		m_travelSinceAnchor = 0;
	m_lastConfirmed.push_back(id);
}

std::vector<TPoint2D> CGvgBuilder::trimmedPath(const TPoint2D& to) const
{
	// Nodes are confirmed from up to confirm_distance away: drop the robot
	// points before its closest approach to the from-node and after its
	// closest approach to the to-node, so the polyline runs node to node.
	if (m_path.empty())
		return {to};
	const TPoint2D from = m_path.front();
	const double window = 2 * m_opts.confirm_distance;
	size_t first = 1, last = m_path.size();  // [first, last)
	double best = 1e9, along = 0;
	for (size_t k = 1; k < m_path.size() && along < window; k++)
	{
		along += (m_path[k] - m_path[k - 1]).norm();
		if ((m_path[k] - from).norm() < best)
		{
			best = (m_path[k] - from).norm();
			first = k;
		}
	}
	best = 1e9;
	along = 0;
	for (size_t k = m_path.size(); k-- > first && along < window;)
	{
		if (k + 1 < m_path.size())
			along += (m_path[k + 1] - m_path[k]).norm();
		if ((m_path[k] - to).norm() < best)
		{
			best = (m_path[k] - to).norm();
			last = k + 1;
		}
	}
	std::vector<TPoint2D> out{from};
	for (size_t k = first; k < last; k++)
		out.push_back(m_path[k]);
	out.push_back(to);
	return out;
}

void CGvgBuilder::closeEdge(uint32_t to, const CPose2D& toFrame, bool revisit)
{
	TGvgEdge e;
	e.id = static_cast<uint32_t>(m_graph.edges.size());
	e.from = static_cast<uint32_t>(m_lastNode);
	e.to = to;
	e.revisit = revisit;
	const std::vector<TPoint2D> path = trimmedPath(toFrame.translation());
	for (size_t k = 0; k < path.size(); k++)
	{
		TPoint2D l;
		m_lastNodeFrame.inverseComposePoint(path[k].x, path[k].y, l.x, l.y);
		e.polyline.push_back(l);
		if (k > 0)
			e.length += (path[k] - path[k - 1]).norm();
	}
	e.widthProfile = m_widths;
	const CPose2D rel = toFrame - m_lastNodeFrame;
	e.relPose.mean = rel;
	const double sxy =
	    m_opts.odo_sigma_xy + m_opts.odo_sigma_xy_per_m * e.length;
	const double syaw =
	    m_opts.odo_sigma_yaw + m_opts.odo_sigma_yaw_per_m * e.length;
	// Both node positions are estimates too; a re-visited node's heading
	// comes from aligning exits, much less certain than odometry.
	const double sNode = m_opts.node_position_sigma;
	const double sAlign = revisit ? m_opts.revisit_yaw_sigma_deg * kDeg : 0;
	e.relPose.cov.setZero();
	e.relPose.cov(0, 0) = e.relPose.cov(1, 1) = sxy * sxy + 2 * sNode * sNode;
	e.relPose.cov(2, 2) = syaw * syaw + sAlign * sAlign;

	// Exits used: leaving the from-node and arriving at the to-node, each
	// measured about 1.5 m along the path.
	auto bearingAlong = [&](bool fromStart)
	{
		const TPoint2D origin = fromStart ? path.front() : path.back();
		for (size_t k = 0; k < path.size(); k++)
		{
			const auto& p = path[fromStart ? k : path.size() - 1 - k];
			if ((p - origin).norm() > 1.5)
				return std::atan2(p.y - origin.y, p.x - origin.x);
		}
		const auto& p = fromStart ? path.back() : path.front();
		return std::atan2(p.y - origin.y, p.x - origin.x);
	};
	auto& from = m_graph.nodes[e.from];
	// Exit bearings of a node are in the odometry frame of its creation:
	// rotate by the drift between that frame and the current one.
	const double driftFrom = m_lastNodeFrame.phi() - from.pose.phi;
	markExit(from, bearingAlong(true) - driftFrom, static_cast<int32_t>(e.id));
	auto& toN = m_graph.nodes[to];
	const double driftTo = toFrame.phi() - toN.pose.phi;
	markExit(toN, bearingAlong(false) - driftTo, static_cast<int32_t>(e.id));
	m_graph.edges.push_back(std::move(e));
}

}  // namespace gvgmap::gvg
