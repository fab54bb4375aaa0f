#include <gvgmap/gvg/explorationPlanning.h>
#include <mrpt/math/wrap2pi.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <set>

namespace gvgmap::gvg
{
namespace
{
constexpr double kExitCircle = 1.0;  // [m] where a path's direction is read
}

int nearestExit(const TMeetPoint& node, double bearing)
{
	int best = -1;
	double bestErr = std::numeric_limits<double>::infinity();
	for (size_t i = 0; i < node.exits.size(); i++)
	{
		const double e =
		    std::abs(mrpt::math::wrapToPi(node.exits[i].bearing - bearing));
		if (e < bestErr)
		{
			bestErr = e;
			best = static_cast<int>(i);
		}
	}
	return best;
}

int exitOfEdge(const TGvgGraph& g, uint32_t node, uint32_t edge)
{
	const auto& n = g.nodes[node];
	for (size_t k = 0; k < n.exits.size(); k++)
		if (n.exits[k].edge == static_cast<int32_t>(edge))
			return static_cast<int>(k);
	// No exit records it: the one towards where its path leaves the node
	// (polyline in the from-node frame), else towards the other node.
	const auto& e = g.edges[edge];
	const auto& f = g.nodes[e.from].pose;
	const double c = std::cos(f.phi), s = std::sin(f.phi);
	const mrpt::math::TPoint2D here(n.pose.x, n.pose.y);
	std::vector<mrpt::math::TPoint2D> path;
	for (const auto& p : e.polyline)
		path.emplace_back(f.x + c * p.x - s * p.y, f.y + s * p.x + c * p.y);
	if (node == e.to)
		std::reverse(path.begin(), path.end());
	const auto& o = g.nodes[node == e.from ? e.to : e.from].pose;
	mrpt::math::TPoint2D towards(o.x, o.y);
	for (const auto& p : path)
		if ((p - here).norm() >= kExitCircle)
		{
			towards = p;
			break;
		}
	return nearestExit(n, std::atan2(towards.y - here.y, towards.x - here.x));
}

std::optional<TExplorationPlan> planNextExit(
    const TGvgGraph& g, uint32_t start, const std::set<uint32_t>& avoidEdges,
    const std::set<std::pair<uint32_t, int>>& avoidExits)
{
	const size_t N = g.nodes.size();
	if (start >= N)
		return std::nullopt;
	const double inf = std::numeric_limits<double>::infinity();
	std::vector<double> dist(N, inf);
	// How each node was reached: previous node and the exit taken there.
	std::vector<std::pair<int, int>> prev(N, {-1, -1});
	std::vector<int> prevEdge(N, -1);
	using Item = std::pair<double, uint32_t>;
	std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
	// Every edge joins its two nodes, whatever their exits record (an exit
	// holds one edge id, a second edge through it must not cut the graph).
	std::vector<std::vector<uint32_t>> incident(N);
	for (const auto& e : g.edges)
		if (e.from < N && e.to < N && e.from != e.to && !avoidEdges.count(e.id))
		{
			incident[e.from].push_back(e.id);
			incident[e.to].push_back(e.id);
		}
	dist[start] = 0;
	open.push({0, start});
	while (!open.empty())
	{
		const auto [d, u] = open.top();
		open.pop();
		if (d > dist[u])
			continue;
		const auto& node = g.nodes[u];
		for (size_t k = 0; k < node.exits.size(); k++)
			if (!node.exits[k].explored &&
			    !avoidExits.count({u, static_cast<int>(k)}))
			{
				// The nearest node with an unexplored exit: Dijkstra pops
				// nodes by distance, so the first one found is it.
				TExplorationPlan p;
				p.goal = u;
				p.goalExit = static_cast<int>(k);
				p.length = d;
				for (int v = static_cast<int>(u); prev[v].first >= 0;
				     v = prev[v].first)
				{
					p.path.insert(
					    p.path.begin(),
					    {static_cast<uint32_t>(prev[v].first), prev[v].second});
					p.edges.insert(
					    p.edges.begin(), static_cast<uint32_t>(prevEdge[v]));
				}
				return p;
			}
		for (uint32_t e : incident[u])
		{
			const auto& edge = g.edges[e];
			const uint32_t v = edge.from == u ? edge.to : edge.from;
			const double nd = d + std::max(edge.length, 1e-3);
			if (nd < dist[v])
			{
				dist[v] = nd;
				prev[v] = {static_cast<int>(u), exitOfEdge(g, u, e)};
				prevEdge[v] = static_cast<int>(e);
				open.push({nd, v});
			}
		}
	}
	return std::nullopt;
}

}  // namespace gvgmap::gvg
