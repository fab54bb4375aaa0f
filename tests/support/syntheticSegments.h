/* Test support: hand-made laser segments with consistent normal-form
 * parameters, for tests that must not depend on the segmenter. */
#pragma once

#include <gvgmap/laser/types.h>
#include <mrpt/core/bits_math.h>

#include <cmath>
#include <utility>

namespace gvgmap::test
{
/** Synthetic segment: p0 gets the lower bearing, (theta, rho) consistent
 * with the end points and rho >= 0, diagonal covariance. */
inline laser::TLineSegment makeSegment(
    mrpt::math::TPoint2D a, mrpt::math::TPoint2D b,
    laser::TEndpointType ea = laser::TEndpointType::Open,
    laser::TEndpointType eb = laser::TEndpointType::Open,
    double sigmaRho = 0.005, double sigmaTheta = mrpt::DEG2RAD(0.2))
{
	if (std::atan2(a.y, a.x) > std::atan2(b.y, b.x))
	{
		std::swap(a, b);
		std::swap(ea, eb);
	}
	laser::TLineSegment s;
	s.p0 = a;
	s.p1 = b;
	s.end0 = ea;
	s.end1 = eb;
	const mrpt::math::TPoint2D d = (b - a) * (1.0 / (b - a).norm());
	mrpt::math::TPoint2D n(-d.y, d.x);
	double rho = n.x * a.x + n.y * a.y;
	if (rho < 0)
	{
		n = n * -1.0;
		rho = -rho;
	}
	s.theta = std::atan2(n.y, n.x);
	s.rho = rho;
	s.cov.setZero();
	s.cov(0, 0) = sigmaTheta * sigmaTheta;
	s.cov(1, 1) = sigmaRho * sigmaRho;
	return s;
}

}  // namespace gvgmap::test
