// CGvgExplorer: junctions the robot saw but never recorded, added to the
// map at the end of the run (gvg/seenJunctions.h).
//
// Two junctions 0.5-1.5 m apart (Intel's (28.2, 28.8) / (29.1, 28.1), the
// T beside Freiburg 079's offset-door pair) are one node on most runs: the
// second lies within same_node_distance of the first and is taken for it,
// or within leave_distance of it, where meet-points are not looked for.
// The local GVGs of the scans around them show both all along. Their
// vertices are gathered over the whole run; the map is changed only once
// the robot has stopped, so the exploration itself is the same.
#include <gvgmap/gvg/CGvgExplorer.h>
#include <gvgmap/gvg/seenJunctions.h>
#include <mrpt/core/bits_math.h>
#include "explorerInternals.h"

#include <cmath>

namespace gvgmap::gvg
{
using mrpt::math::TPose2D;
using namespace explorer_detail;

void CGvgExplorer::recordSightings(const TPose2D& pose)
{
	if (m_opts.seen_junction_views > 0)
		addSightings(m_sightings, m_gvg, pose, kSightingRange, m_time);
}

void CGvgExplorer::addSeenJunctions()
{
	TSeenJunctionParams p;
	p.views = m_opts.seen_junction_views;
	// Near enough to the nearest node to have been taken for it.
	p.maxDistance = m_opts.same_node_distance + p.cluster;
	// Their other branches must not lead into unseen space: the robot did
	// not check the junction then. Unlike at a bend, a short branch
	// (isSpur()) is kept: that test dropped 5 true junctions of Intel seeds
	// 1-30 and no false one.
	const auto newCheck = [this](const TGvgGraph&, uint32_t n, int exit)
	{ return !frontierBeyond(n, exit); };
	// A bend's branch: nor into a pocket of its disc (the corner beside
	// Freiburg 079's corridor bend at (6.2, 11.3)).
	const auto bendCheck = [this](const TGvgGraph&, uint32_t n, int exit)
	{ return !frontierBeyond(n, exit) && !isSpur(n, exit); };
	const auto retype = [this](TMeetPoint& n) { exitsChanged(n, false); };
	const auto changes = gvg::addSeenJunctions(
	    m_graph, m_sightings, p, newCheck, bendCheck, retype,
	    m_droppedJunctions);
	logSeenJunctions(changes);
	// Last: it shifts node ids.
	for (const auto& at :
	     gvg::mergeWeakJunctions(m_graph, m_sightings, p, retype))
		if (logger)
			logger(
			    "end: junction node at (" + std::to_string(at.x) + ", " +
			    std::to_string(at.y) +
			    ") merged into the one seen far more often beside it");
}

void CGvgExplorer::logSeenJunctions(const TSeenJunctionChanges& changes) const
{
	if (!logger)
		return;
	for (uint32_t id : changes.bends)
		logger(
		    "end: node " + std::to_string(id) +
		    " seen as a junction: its third branch back");
	for (uint32_t id : changes.moved)
		logger(
		    "end: node " + std::to_string(id) + " moved to (" +
		    std::to_string(m_graph.nodes[id].pose.x) + ", " +
		    std::to_string(m_graph.nodes[id].pose.y) +
		    "), where its junction was seen most");
	for (uint32_t id : changes.added)
	{
		const auto& n = m_graph.nodes[id];
		logger(
		    "end: junction seen " + std::to_string(n.observations) +
		    " times at (" + std::to_string(n.pose.x) + ", " +
		    std::to_string(n.pose.y) + "): node " + std::to_string(id));
	}
}

}  // namespace gvgmap::gvg
