/* gvgmap: exit bookkeeping and the choice of the next unexplored exit
 * (paper section 2: the robot goes on until no "remaining path" is left). */
#pragma once

#include <gvgmap/gvg/TGvgGraph.h>

#include <optional>
#include <set>
#include <vector>

namespace gvgmap::gvg
{
/** The exit of `node` whose bearing is nearest to `bearing` [rad]; -1 when
 * the node has no exit. */
int nearestExit(const TMeetPoint& node, double bearing);

/** The exit of `node` that `edge` leaves it by: the one recording it, else
 * the one nearest to its path's direction (-1 if the node has no exit). */
int exitOfEdge(const TGvgGraph& g, uint32_t node, uint32_t edge);

/** Where to go next from `start`: the nearest node (by path length over
 * the graph's edges, Dijkstra) having an unexplored exit, and the path to
 * it as a list of (node, exit to leave it through). Empty `path` with
 * `goal == start`: an exit of `start` itself is unexplored; nullopt: no
 * unexplored exit is reachable (exploration is complete). Edges in
 * `avoidEdges` are not travelled (the robot failed to follow them), exits
 * (node, exit) in `avoidExits` not chosen (it failed to take them). */
struct TExplorationPlan
{
	uint32_t goal = 0;
	int goalExit = -1;  //!< the unexplored exit to take at the goal
	std::vector<std::pair<uint32_t, int>> path;  //!< (node, exit) hops
	std::vector<uint32_t> edges;                 //!< the edge of each hop
	double length = 0;                           //!< [m] along known edges
};
std::optional<TExplorationPlan> planNextExit(
    const TGvgGraph& g, uint32_t start,
    const std::set<uint32_t>& avoidEdges = {},
    const std::set<std::pair<uint32_t, int>>& avoidExits = {});

}  // namespace gvgmap::gvg
