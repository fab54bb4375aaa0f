/* Test support: exact ray casting of a planar laser scan against wall
 * segments given in the robot frame (the truth the tests compare with). */
#pragma once

#include <mrpt/math/TPoint2D.h>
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
