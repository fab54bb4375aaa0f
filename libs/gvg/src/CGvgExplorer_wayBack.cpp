// CGvgExplorer: the way back to the node left over the robot's own trail,
// when the watchdog finds it stuck in a pocket of clutter.
#include <gvgmap/gvg/CGvgExplorer.h>
#include <gvgmap/gvg/trail.h>
#include "explorerInternals.h"

#include <algorithm>
#include <cmath>

namespace gvgmap::gvg
{
using mrpt::math::TPoint2D;
using mrpt::math::TPose2D;
using namespace explorer_detail;

bool CGvgExplorer::startWayBack(const TPose2D& pose)
{
	// Furniture seed 13: from a junction between table rows the robot
	// followed an exit into a passage 0.7 m wide between a wall and the
	// tables; pinned there, planning again "from the node" sent it along
	// the passage's GVG again and again. The way it came in is free.
	const TPoint2D here(pose.x, pose.y);
	if (m_prevNode < 0 || (here - m_lastNodePos).norm() < kWayBackFrom)
		return false;
	const size_t first =
	    m_path.size() > kWayBackPoses ? m_path.size() - kWayBackPoses : 0;
	size_t since = m_path.size();
	for (size_t i = m_path.size(); i-- > first;)
		if (std::hypot(
		        m_path[i].x - m_lastNodePos.x, m_path[i].y - m_lastNodePos.y) <
		    kWayBackNear)
		{
			since = i;
			break;
		}
	if (since == m_path.size())
		return false;
	const std::vector<TPose2D> trail(m_path.begin() + since, m_path.end());
	auto way = wayBackOverTrail(
	    trail, here, m_lastNodePos, kWayBackLink, kWayBackNear + kWayBackLink);
	double length = 0;
	for (size_t i = 1; i < way.size(); i++)
		length += (way[i] - way[i - 1]).norm();
	if (way.size() < 2 || length > kWayBackLength)
		return false;
	if (logger)
		logger(
		    "back to node " + std::to_string(m_prevNode) +
		    " over its own trail, " + std::to_string(length) + " m");
	endLook();
	m_wayBack = std::move(way);
	m_wayBackIndex = 0;
	m_wayBackMoved = m_time;
	m_wayBackEnd = m_time + kWayBackTime + length / kWayBackSpeed;
	m_mode = "way_back";
	m_turning = false;
	m_candidate.reset();
	m_challenger.reset();
	return true;
}

void CGvgExplorer::wayBackStep(const TPose2D& pose, double& v, double& w)
{
	const TPoint2D here(pose.x, pose.y);
	const auto at = pursuePath(
	    m_wayBack, m_wayBackIndex, kTravelWindow, here, kWayBackLookahead);
	// Stalled: 30 s without getting on, once it has set off (until then
	// only the time the way is given counts: counting from the start too
	// left furniture seed 11 incomplete, 29 of 30 runs complete).
	if (at.nearest > m_wayBackIndex || m_wayBackIndex == 0)
		m_wayBackMoved = m_time;
	m_wayBackIndex = at.nearest;
	const bool stalled = m_time - m_wayBackMoved > kWayBackStall;
	const bool reached = (m_wayBack.back() - here).norm() < kWayBackNear;
	if (reached || stalled || at.distance > kPathLost || m_time > m_wayBackEnd)
	{
		// There, or off the way: on from the node as before (the watchdog
		// gave up what it was doing).
		if (logger)
			logger(
			    std::string("way back ") + (reached ? "done" : "given up") +
			    ": on from node " + std::to_string(m_prevNode));
		m_wayBack.clear();
		m_progressPos = here;
		m_progressTime = m_time;
		m_frontierTrip = true;
		arriveFromMap(static_cast<uint32_t>(m_prevNode), pose);
		return;
	}
	const double c = std::cos(pose.phi), s = std::sin(pose.phi);
	const TPoint2D d = m_wayBack[at.target] - here;
	const TPoint2D t(c * d.x + s * d.y, -s * d.x + c * d.y);
	// Facing the way before driving it: an arc cut short sweeps beside the
	// trail, where the pocket may have no room.
	const double err = std::atan2(t.y, t.x);
	if (std::abs(err) > kWayBackAligned)
	{
		v = 0;
		w = std::clamp(1.5 * err, -m_opts.max_w, m_opts.max_w);
		return;
	}
	steerTowards(t, m_opts, v, w);
}

}  // namespace gvgmap::gvg
