#include <gvgmap/sim/CPurePursuit.h>
#include <mrpt/core/exceptions.h>
#include <mrpt/math/wrap2pi.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace gvgmap::sim
{
using mrpt::math::TPoint2D;

CPurePursuit::CPurePursuit(
    std::vector<TPoint2D> path, const TPurePursuitOptions& o)
    : m_path(std::move(path)), m_opts(o)
{
	if (m_path.size() < 2)
		throw std::invalid_argument("a path needs at least 2 waypoints");
	m_cum.push_back(0);
	for (size_t i = 1; i < m_path.size(); i++)
		m_cum.push_back(m_cum.back() + (m_path[i] - m_path[i - 1]).norm());
	if (m_cum.back() <= 0)
		throw std::invalid_argument("all waypoints are the same point");
}

double CPurePursuit::initialHeading() const
{
	for (size_t i = 1; i < m_path.size(); i++)
	{
		const TPoint2D d = m_path[i] - m_path[0];
		if (d.norm() > 1e-6)
			return std::atan2(d.y, d.x);
	}
	return 0;
}

TPoint2D CPurePursuit::pointAt(double s) const
{
	s = std::clamp(s, 0.0, m_cum.back());
	size_t i = std::upper_bound(m_cum.begin(), m_cum.end(), s) - m_cum.begin();
	i = std::clamp<size_t>(i, 1, m_path.size() - 1);
	const double seg = m_cum[i] - m_cum[i - 1];
	const double t = seg > 0 ? (s - m_cum[i - 1]) / seg : 0;
	return m_path[i - 1] + (m_path[i] - m_path[i - 1]) * t;
}

void CPurePursuit::command(
    const mrpt::math::TPose2D& pose, double& v, double& w)
{
	v = w = 0;
	if (m_arrived)
		return;
	const TPoint2D p(pose.x, pose.y);
	const double remaining = (m_path.back() - p).norm();
	if (m_progress > m_cum.back() - m_opts.lookahead &&
	    remaining < m_opts.goal_tolerance)
	{
		m_arrived = true;
		return;
	}
	// Project on the path, only forwards and within a window, so that a
	// path passing twice by the same place is followed in order.
	double best = m_progress, bestD = 1e18;
	const double window = 2 * m_opts.lookahead + 1.0;
	for (double s = m_progress;
	     s <= std::min(m_cum.back(), m_progress + window); s += 0.02)
	{
		const double d = (pointAt(s) - p).norm();
		if (d < bestD)
		{
			bestD = d;
			best = s;
		}
	}
	m_progress = best;
	const TPoint2D target = pointAt(m_progress + m_opts.lookahead);
	const TPoint2D d = target - p;
	const double alpha = mrpt::math::wrapToPi(std::atan2(d.y, d.x) - pose.phi);
	if (std::abs(alpha) > mrpt::DEG2RAD(m_opts.turn_in_place_deg))
	{
		w = std::clamp(2.0 * alpha, -m_opts.max_w, m_opts.max_w);
		return;
	}
	const double L = std::max(d.norm(), 1e-3);
	const double toGoal = m_cum.back() - m_progress;
	v = std::min(m_opts.max_v, std::max(0.05, 0.8 * toGoal)) * std::cos(alpha);
	w = std::clamp(v * 2 * std::sin(alpha) / L, -m_opts.max_w, m_opts.max_w);
}

std::vector<TPoint2D> parseWaypoints(const std::string& text)
{
	std::vector<TPoint2D> out;
	std::stringstream ss(text);
	std::string item;
	while (std::getline(ss, item, ';'))
	{
		if (item.find_first_not_of(" \t") == std::string::npos)
			continue;
		double x, y;
		char comma;
		std::istringstream is(item);
		if (!(is >> x >> comma >> y) || comma != ',' || !std::isfinite(x) ||
		    !std::isfinite(y))
			throw std::invalid_argument(
			    "bad waypoint '" + item + "' (expected x,y)");
		std::string rest;
		if (is >> rest)
			throw std::invalid_argument(
			    "bad waypoint '" + item + "' (expected x,y)");
		out.push_back({x, y});
	}
	return out;
}

std::vector<TPoint2D> loadPathFile(const std::string& file)
{
	std::ifstream f(file);
	if (!f)
		throw std::runtime_error(file + ": cannot open file");
	std::vector<TPoint2D> out;
	std::string line;
	for (int n = 1; std::getline(f, line); n++)
	{
		const auto hash = line.find('#');
		if (hash != std::string::npos)
			line.resize(hash);
		std::replace(line.begin(), line.end(), ',', ' ');
		std::istringstream is(line);
		double x, y;
		if (!(is >> x))
		{
			if (line.find_first_not_of(" \t\r") == std::string::npos)
				continue;
			throw std::runtime_error(
			    file + ":" + std::to_string(n) + ": expected 'x y'");
		}
		if (!(is >> y) || !std::isfinite(x) || !std::isfinite(y))
			throw std::runtime_error(
			    file + ":" + std::to_string(n) + ": expected 'x y'");
		out.push_back({x, y});
	}
	if (out.size() < 2)
		throw std::runtime_error(file + ": a path needs at least 2 points");
	return out;
}

}  // namespace gvgmap::sim
