#include <gvgmap/gvg/trail.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <queue>

namespace gvgmap::gvg
{
using mrpt::math::TPoint2D;

std::vector<TPoint2D> wayBackOverTrail(
    const std::vector<mrpt::math::TPose2D>& trail, const TPoint2D& from,
    const TPoint2D& to, double link, double near)
{
	// One point per cell a third of the link wide (a robot turning or
	// stuck on the spot leaves thousands of poses in one place), hashed by
	// cell to find the links.
	const double cell = link / 3;
	using TCell = std::pair<long, long>;
	auto cellOf = [&](const TPoint2D& p)
	{ return TCell(std::lround(p.x / cell), std::lround(p.y / cell)); };
	std::map<TCell, size_t> index;
	std::vector<TPoint2D> pts;
	for (const auto& q : trail)
		if (index.emplace(cellOf({q.x, q.y}), pts.size()).second)
			pts.emplace_back(q.x, q.y);
	auto nearest = [&](const TPoint2D& p)
	{
		size_t best = pts.size();
		double d = near;
		for (size_t i = 0; i < pts.size(); i++)
			if ((pts[i] - p).norm() < d)
			{
				d = (pts[i] - p).norm();
				best = i;
			}
		return best;
	};
	const size_t s = nearest(from), t = nearest(to);
	if (s == pts.size() || t == pts.size())
		return {};
	// Dijkstra over the links.
	const long reach = static_cast<long>(std::ceil(link / cell));
	std::vector<double> dist(pts.size(), std::numeric_limits<double>::max());
	std::vector<size_t> prev(pts.size(), pts.size());
	using TItem = std::pair<double, size_t>;
	std::priority_queue<TItem, std::vector<TItem>, std::greater<>> open;
	dist[s] = 0;
	open.push({0, s});
	while (!open.empty())
	{
		const auto [d, i] = open.top();
		open.pop();
		if (d > dist[i])
			continue;
		if (i == t)
			break;
		const TCell c = cellOf(pts[i]);
		for (long dx = -reach; dx <= reach; dx++)
			for (long dy = -reach; dy <= reach; dy++)
			{
				const auto it = index.find({c.first + dx, c.second + dy});
				if (it == index.end())
					continue;
				const size_t j = it->second;
				const double l = (pts[j] - pts[i]).norm();
				if (l < link && d + l < dist[j])
				{
					dist[j] = d + l;
					prev[j] = i;
					open.push({dist[j], j});
				}
			}
	}
	if (dist[t] == std::numeric_limits<double>::max())
		return {};
	std::vector<TPoint2D> way;
	for (size_t i = t; i != pts.size(); i = prev[i])
		way.insert(way.begin(), pts[i]);
	return way;
}

}  // namespace gvgmap::gvg
