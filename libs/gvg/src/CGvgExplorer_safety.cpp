// CGvgExplorer: safety: speed limits near obstacles, escapes when
// pinned, and the memory of obstacles seen by the laser.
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

double safeSpeed(
    const std::vector<TPoint2D>& obstacles, double v, double w,
    double robotRadius)
{
	const double R = robotRadius + 0.03;
	// Along the arc the command describes, the first footprint position
	// that comes nearer than R to an obstacle it is approaching.
	const double k = v > 1e-3 ? w / v : 0;
	for (double len = 0.02; len <= 1.0; len += 0.02)
	{
		const TPoint2D c =
		    std::abs(k) < 1e-6
		        ? TPoint2D(len, 0)
		        : TPoint2D(std::sin(k * len) / k, (1 - std::cos(k * len)) / k);
		for (const auto& p : obstacles)
		{
			const double d = (p - c).norm();
			if (d < R && d < p.norm() - 1e-3)
				return std::max(0.0, len - 0.05);
		}
	}
	return 1.0;
}

std::optional<double> escapeHeading(
    const std::vector<TPoint2D>& obstacles, double robotRadius, double step)
{
	auto clearance = [&](const TPoint2D& c)
	{
		double m = std::numeric_limits<double>::infinity();
		for (const auto& p : obstacles)
			m = std::min(m, (p - c).norm());
		return m;
	};
	std::optional<double> best;
	double bestClearance = clearance({0, 0}) + kEscapeGain;
	std::vector<TPoint2D> turned(obstacles.size());
	for (int k = 0; k < kEscapeHeadings; k++)
	{
		const double a = wrapToPi(2 * M_PI * k / kEscapeHeadings);
		const double c = std::cos(a), s = std::sin(a);
		for (size_t i = 0; i < obstacles.size(); i++)
			turned[i] = {
			    c * obstacles[i].x + s * obstacles[i].y,
			    -s * obstacles[i].x + c * obstacles[i].y};
		if (safeSpeed(turned, kEscapeSpeed, 0, robotRadius) < step)
			continue;  // not `step` free for the footprint
		const double end = clearance({step * c, step * s});
		if (end > bestClearance)
		{
			bestClearance = end;
			best = a;
		}
	}
	return best;
}

bool CGvgExplorer::escapeStep(
    const TPose2D& odometry, const std::vector<TPoint2D>& near, double& v,
    double& w)
{
	if (!m_escapeHeading)
		return false;
	const double moved =
	    std::hypot(odometry.x - m_escapeFrom.x, odometry.y - m_escapeFrom.y);
	const double err = wrapToPi(*m_escapeHeading - odometry.phi);
	w = std::clamp(1.5 * err, -m_opts.max_w, m_opts.max_w);
	v = 0;
	if (std::abs(err) > kEscapeAligned)
		return true;  // turning to it in place
	const double safe = safeSpeed(near, kEscapeSpeed, w, m_opts.robot_radius);
	if (moved < kEscapeDistance && safe >= 0.02 &&
	    m_time - m_escapeStart < kEscapeTime)
	{
		v = std::min(kEscapeSpeed, safe);
		return true;
	}
	m_escapeHeading.reset();
	m_escapeEnd = m_time;
	v = w = 0;
	return false;
}

bool scanSeesBeyond(
    const mrpt::obs::CObservation2DRangeScan& scan,
    const mrpt::poses::CPose2D& robot, const TPoint2D& p, double margin)
{
	const size_t N = scan.getScanSize();
	if (N < 2)
		return false;
	TPoint2D r;
	robot.inverseComposePoint(p.x, p.y, r.x, r.y);
	const double sx = scan.sensorPose.x(), sy = scan.sensorPose.y();
	const double range = std::hypot(r.x - sx, r.y - sy);
	double a = wrapToPi(std::atan2(r.y - sy, r.x - sx) - scan.sensorPose.yaw());
	if (!scan.rightToLeft)
		a = -a;
	const double half = scan.aperture / 2;
	if (std::abs(a) > half)
		return false;
	const long i = std::lround((a + half) / (scan.aperture / (N - 1)));
	for (long j = i - 1; j <= i + 1; j++)
		if (j < 0 || j >= static_cast<long>(N) ||
		    !scan.getScanRangeValidity(j) ||
		    scan.getScanRange(j) <= range + margin)
			return false;
	return true;
}

void CGvgExplorer::forgetSeenThrough(
    const mrpt::obs::CObservation2DRangeScan& scan,
    const mrpt::poses::CPose2D& robot)
{
	// A remembered return in the field of view that the beams around its
	// bearing now see beyond is gone, as a costmap clears along its rays:
	// the odometry drifted since (turns on the spot smear the memory, and
	// a robot turning to and fro among chairs ends up walled in by ghosts),
	// or it was noise.
	for (auto it = m_nearObstacles.begin(); it != m_nearObstacles.end();)
		if (scanSeesBeyond(scan, robot, it->second, kSeenThroughMargin))
			it = m_nearObstacles.erase(it);
		else
			++it;
}

void CGvgExplorer::rememberObstacles(
    const mrpt::obs::CObservation2DRangeScan& scan, const TPose2D& odometry)
{
	// Near returns kept while the robot stays near them (odometry frame, one
	// per cell): the laser sees only ahead, an arc also sweeps beside the
	// robot, and a robot creeping or turning on the spot has long left the
	// scans that saw what is now beside it.
	const mrpt::poses::CPose2D robot(odometry);
	forgetSeenThrough(scan, robot);
	for (const auto& q : laser::filterScan(scan, m_opts.filter).points)
	{
		if (std::hypot(q.x - scan.sensorPose.x(), q.y - scan.sensorPose.y()) >
		    kNearReturn)
			continue;
		TPoint2D p;
		robot.composePoint(q.x, q.y, p.x, p.y);
		const auto key = std::make_pair(
		    static_cast<long>(std::floor(p.x / kObstacleCell)),
		    static_cast<long>(std::floor(p.y / kObstacleCell)));
		m_nearObstacles.emplace(key, p);
	}
	for (auto it = m_nearObstacles.begin(); it != m_nearObstacles.end();)
		if (std::hypot(it->second.x - odometry.x, it->second.y - odometry.y) >
		    kObstacleMemory)
			it = m_nearObstacles.erase(it);
		else
			++it;
}

}  // namespace gvgmap::gvg
