#include <gvgmap/gvg/explorationPlanning.h>
#include <mrpt/math/wrap2pi.h>

#include <cmath>
#include <limits>
#include <queue>

namespace gvgmap::gvg
{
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

std::optional<TExplorationPlan> planNextExit(const TGvgGraph& g, uint32_t start)
{
	const size_t N = g.nodes.size();
	if (start >= N)
		return std::nullopt;
	const double inf = std::numeric_limits<double>::infinity();
	std::vector<double> dist(N, inf);
	// How each node was reached: previous node and the exit taken there.
	std::vector<std::pair<int, int>> prev(N, {-1, -1});
	using Item = std::pair<double, uint32_t>;
	std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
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
			if (!node.exits[k].explored)
			{
				// The nearest node with an unexplored exit: Dijkstra pops
				// nodes by distance, so the first one found is it.
				TExplorationPlan p;
				p.goal = u;
				p.goalExit = static_cast<int>(k);
				p.length = d;
				for (int v = static_cast<int>(u); prev[v].first >= 0;
				     v = prev[v].first)
					p.path.insert(
					    p.path.begin(),
					    {static_cast<uint32_t>(prev[v].first), prev[v].second});
				return p;
			}
		for (size_t k = 0; k < node.exits.size(); k++)
		{
			const int e = node.exits[k].edge;
			if (e < 0 || e >= static_cast<int>(g.edges.size()))
				continue;
			const auto& edge = g.edges[e];
			const uint32_t v = edge.from == u ? edge.to : edge.from;
			const double nd = d + std::max(edge.length, 1e-3);
			if (nd < dist[v])
			{
				dist[v] = nd;
				prev[v] = {static_cast<int>(u), static_cast<int>(k)};
				open.push({nd, v});
			}
		}
	}
	return std::nullopt;
}

}  // namespace gvgmap::gvg
