// CGvgExplorer: looking round at a dead end or in a room, and the
// junction where the way in meets a room's axis.
#include <gvgmap/gvg/CGvgExplorer.h>
#include <mrpt/math/wrap2pi.h>
#include "explorerInternals.h"

#include <algorithm>
#include <cmath>

namespace gvgmap::gvg
{
using mrpt::math::TPoint2D;
using mrpt::math::TPose2D;
using mrpt::math::wrapToPi;
using namespace explorer_detail;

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
			    m_openSpaces.enclosedDeadEnd(
			        pw, m.clearance, m.exitBearings.front() + pose.phi))
				addView(m_lookAxisEnds, pw, m_opts.track_distance);
			if (lookedThrough(pw) || d < m_opts.leave_distance + kLookBeyond ||
			    std::abs(wrapToPi(bearing(c.position, pw) - back)) <
			        kSameExitAngle ||
			    !m_openSpaces.enclosedDeadEnd(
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
	auto axis = axisJunction(node, pose);
	if (!axis && m_passedThrough)
		axis = wayInJunction(node);
	if (ends.size() == 1 && !axis && !m_passedThrough)
	{
		// No node here: the GVG goes on (round a door leaf) to that end.
		// Once per edge: from that end, this one would be the end beyond.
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

std::optional<CGvgExplorer::TCandidate> CGvgExplorer::wayInJunction(
    const TCandidate& end) const
{
	// The first look, seen from the door, took the way in's end for a dead
	// end and found the GVG going on to this end (Freiburg 079's room at
	// (32.7, 14.7) on seed 2: the room's short east part was out of sight
	// and no axis end was seen from here). The junction this look sees
	// there, the way in coming into it from across the way here, is where
	// the way in meets the room's axis; the axis goes on beyond it. If it
	// does not (a corner), the robot comes back through that exit having
	// reached nothing and the exit is dropped at the end (dropSpurExits()).
	if (m_lookedThrough.empty())
		return std::nullopt;
	const TPoint2D first = m_lookedThrough.back();
	for (const auto& [q, n] : m_lookJunctions)
	{
		if (n < kLookViews || (q - first).norm() >= kAxisSnap ||
		    (q - end.position).norm() < kAxisEndMin)
			continue;
		const auto into = lastEntry(m_edgePath, q, kAxisWayInto);
		if (!into)
			continue;
		const double toEnd = bearing(q, end.position);
		const double wayIn = bearing(q, *into);
		if (std::abs(std::sin(wayIn - toEnd)) < std::sin(kAxisAcross))
			continue;
		TCandidate j = end;
		j.position = q;
		j.deadEnd = false;
		j.seenExits = {toEnd};
		j.exits = {toEnd, wayIn, wrapToPi(toEnd + M_PI)};
		return j;
	}
	return std::nullopt;
}

}  // namespace gvgmap::gvg
