/* Test support: exact ray casting of a planar laser scan against wall
 * segments given in the robot frame (the truth the tests compare with). */
#pragma once

#include <mrpt/math/TPoint2D.h>
#include <mrpt/math/TPose2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/random/RandomGenerators.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace gvgmap::test
{
struct TWall
{
	mrpt::math::TPoint2D a, b;
};

inline mrpt::obs::CObservation2DRangeScan castScan(
    const std::vector<TWall>& walls, size_t beams = 361, double aperture = M_PI,
    bool rightToLeft = true, mrpt::poses::CPose3D sensorPose = {},
    double noise = 0, double maxRange = 30, unsigned seed = 1234)
{
	mrpt::obs::CObservation2DRangeScan s;
	s.aperture = static_cast<float>(aperture);
	s.rightToLeft = rightToLeft;
	s.maxRange = static_cast<float>(maxRange);
	s.sensorPose = sensorPose;
	s.resizeScan(beams);
	mrpt::random::CRandomGenerator rng(seed);
	for (size_t i = 0; i < beams; i++)
	{
		const double a = s.getScanAngle(i) + sensorPose.yaw();
		const double ox = sensorPose.x(), oy = sensorPose.y();
		double best = maxRange;
		for (const auto& w : walls)
		{
			// Solve o + t d = w.a + u (w.b - w.a).
			const double dx = std::cos(a), dy = std::sin(a);
			const double ex = w.b.x - w.a.x, ey = w.b.y - w.a.y;
			const double den = dx * (-ey) - dy * (-ex);
			if (std::abs(den) < 1e-12)
				continue;
			const double rx = w.a.x - ox, ry = w.a.y - oy;
			const double t = (rx * (-ey) - ry * (-ex)) / den;
			const double u = (dx * ry - dy * rx) / den;
			if (t > 0 && u >= 0 && u <= 1)
				best = std::min(best, t);
		}
		const double r =
		    best +
		    (best < maxRange ? noise * rng.drawGaussian1D_normalized() : 0);
		s.setScanRange(i, static_cast<float>(r));
		s.setScanRangeValidity(i, best < maxRange);
	}
	return s;
}

/** Walls of an axis-aligned box [x0,x1]x[y0,y1]. */
inline std::vector<TWall> box(double x0, double y0, double x1, double y1)
{
	return {
	    {{x0, y0}, {x1, y0}},
	    {{x1, y0}, {x1, y1}},
	    {{x1, y1}, {x0, y1}},
	    {{x0, y1}, {x0, y0}}};
}
}  // namespace gvgmap::test

namespace gvgmap::test
{
/** Walls expressed in the frame of a robot at `pose` (world frame). */
inline std::vector<TWall> wallsInRobotFrame(
    const std::vector<TWall>& world, const mrpt::math::TPose2D& pose)
{
	std::vector<TWall> out;
	const double c = std::cos(pose.phi), s = std::sin(pose.phi);
	auto tr = [&](const mrpt::math::TPoint2D& p)
	{
		const double dx = p.x - pose.x, dy = p.y - pose.y;
		return mrpt::math::TPoint2D(c * dx + s * dy, -s * dx + c * dy);
	};
	for (const auto& w : world)
		out.push_back({tr(w.a), tr(w.b)});
	return out;
}

/** Poses every `step` metres along a polyline of waypoints, heading along
 * each leg (the robot turns on the spot at the waypoints). */
inline std::vector<mrpt::math::TPose2D> drivePath(
    const std::vector<mrpt::math::TPoint2D>& wps, double step = 0.1)
{
	std::vector<mrpt::math::TPose2D> out;
	for (size_t i = 0; i + 1 < wps.size(); i++)
	{
		const auto d = wps[i + 1] - wps[i];
		const double L = d.norm(), yaw = std::atan2(d.y, d.x);
		for (double t = 0; t < L; t += step)
			out.emplace_back(
			    wps[i].x + d.x * t / L, wps[i].y + d.y * t / L, yaw);
	}
	return out;
}

/** A "ladder" of corridors 2 m wide: centre lines on the rectangle
 * [0,20]x[0,10] plus the rung x = 10. T junctions at (10,0), (10,10). */
inline std::vector<TWall> ladderWorld()
{
	std::vector<TWall> w = box(-1, -1, 21, 11);
	for (const auto& b : {box(1, 1, 9, 9), box(11, 1, 19, 9)})
		w.insert(w.end(), b.begin(), b.end());
	return w;
}
}  // namespace gvgmap::test
