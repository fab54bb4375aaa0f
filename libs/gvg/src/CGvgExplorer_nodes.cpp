// CGvgExplorer: meet-points: candidates, branch votes, exits, offset
// pairs, arrival at a node (new or re-visited) and the re-visit heading.
#include <gvgmap/gvg/CGvgExplorer.h>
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

void CGvgExplorer::exitsChanged(TMeetPoint& n, bool deadEnd) const
{
	n.degree = static_cast<uint32_t>(n.exits.size());
	n.type = nodeType(n, deadEnd, n.pose.phi, m_opts.open_space_clearance);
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
	exitsChanged(n, false);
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
	if (c.deadEnd || c.pairViews < kPairViews ||
	    kPairShare * c.pairViews < c.singleViews)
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

double CGvgExplorer::arrivalBearing(
    const TPoint2D& at, const TPose2D& pose) const
{
	const double r = m_opts.exit_circle_radius;
	// A node recorded away from the robot (where a room's way in meets its
	// axis, seen from the room's end): the way in is where the path last came
	// into its circle, not the way to the robot.
	if (!m_edgePath.empty() && (m_edgePath.back() - at).norm() >= r)
		if (const auto entry = lastEntry(m_edgePath, at, r))
			return bearing(at, *entry);
	const size_t kIn = firstOutside(m_edgePath, 0, at, r, true);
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
		if (node.exits[in].edge < 0)
			m_cameBackExits.insert({id, node.exits[in].bearing});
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

}  // namespace gvgmap::gvg
