/* gvgmap: small 2D geometry shared by the GVG code and the simulator. */
#pragma once

#include <mrpt/math/TPoint2D.h>

#include <algorithm>
#include <cmath>

namespace gvgmap::gvg
{
/** Distance from p to the segment a-b. sqrt, not hypot: it sits in the
 * inner loops of the local GVG and of the exact world GVG. */
inline double distancePointSegment(
    const mrpt::math::TPoint2D& p, const mrpt::math::TPoint2D& a,
    const mrpt::math::TPoint2D& b)
{
	const double ex = b.x - a.x, ey = b.y - a.y;
	const double l2 = ex * ex + ey * ey;
	const double t =
	    l2 > 0
	        ? std::clamp(((p.x - a.x) * ex + (p.y - a.y) * ey) / l2, 0.0, 1.0)
	        : 0.0;
	const double dx = p.x - (a.x + t * ex), dy = p.y - (a.y + t * ey);
	return std::sqrt(dx * dx + dy * dy);
}

/** A finite Voronoi edge as a curve p(s), s in [0,1]: the straight piece
 * v0-v1, or (between a point site and a segment site) a parabola arc.
 * Boost.Polygon gives only the end points of a curved edge; its chord can
 * cut through an obstacle (the passage beside a box seen from the front). */
struct TVoronoiCurve
{
	mrpt::math::TPoint2D v0, v1;
	bool parabola = false;
	mrpt::math::TPoint2D focusFoot, axis, normal;  // parabola frame
	double h = 0, x0 = 0, x1 = 0;

	/** Makes it the parabola with focus P and directrix the line a-b. */
	void setParabola(
	    const mrpt::math::TPoint2D& P, const mrpt::math::TPoint2D& a,
	    const mrpt::math::TPoint2D& b)
	{
		const mrpt::math::TPoint2D d = b - a;
		const double L = d.norm();
		if (L <= 0)
			return;
		axis = d * (1.0 / L);
		focusFoot = a + axis * dot(P - a, axis);
		const mrpt::math::TPoint2D n = P - focusFoot;
		h = n.norm();
		if (h < 1e-9)
			return;
		normal = n * (1.0 / h);
		x0 = dot(v0 - focusFoot, axis);
		x1 = dot(v1 - focusFoot, axis);
		parabola = true;
	}
	mrpt::math::TPoint2D at(double s) const
	{
		if (s <= 0)
			return v0;
		if (s >= 1)
			return v1;
		if (!parabola)
			return v0 + (v1 - v0) * s;
		const double x = x0 + (x1 - x0) * s;
		const double y = (x * x + h * h) / (2 * h);
		return focusFoot + axis * x + normal * y;
	}
	/** Length of the arc between parameters s0 and s1 (16 chords). */
	double approxLength(double s0 = 0, double s1 = 1) const
	{
		if (!parabola)
			return (v1 - v0).norm() * (s1 - s0);
		double L = 0;
		for (int i = 0; i < 16; i++)
			L += (at(s0 + (s1 - s0) * (i + 1) / 16.0) -
			      at(s0 + (s1 - s0) * i / 16.0))
			         .norm();
		return L;
	}

	/** The parameter interval [s0, s1] outside of which the curve is
	 * farther than `radius` from `centre` (conservative for a parabola).
	 * False when the whole curve is. Voronoi vertices of nearly parallel
	 * walls lie kilometres away: sampling such an edge whole is wasted. */
	bool clipToDisc(
	    const mrpt::math::TPoint2D& centre, double radius, double& s0,
	    double& s1) const
	{
		s0 = 0;
		s1 = 1;
		if (parabola)
		{
			// |p - focusFoot| >= max(|x|, y) with y = (x^2 + h^2) / 2h:
			// out when either exceeds radius + D.
			const double far = radius + (focusFoot - centre).norm();
			if (2 * h * far - h * h < 0)
				return false;
			const double lim = std::min(far, std::sqrt(2 * h * far - h * h));
			const double dx = x1 - x0;
			if (std::abs(dx) < 1e-12)
				return std::abs(x0) <= lim;
			double a = (-lim - x0) / dx, b = (lim - x0) / dx;
			if (a > b)
				std::swap(a, b);
			s0 = std::max(0.0, a);
			s1 = std::min(1.0, b);
			return s0 <= s1;
		}
		const mrpt::math::TPoint2D d = v1 - v0, f = v0 - centre;
		const double A = dot(d, d), B = 2 * dot(f, d),
		             C = dot(f, f) - radius * radius;
		if (A < 1e-18)
			return C <= 0;
		const double disc = B * B - 4 * A * C;
		if (disc < 0)
			return false;
		const double r = std::sqrt(disc);
		s0 = std::max(0.0, (-B - r) / (2 * A));
		s1 = std::min(1.0, (-B + r) / (2 * A));
		return s0 <= s1;
	}

private:
	static double dot(
	    const mrpt::math::TPoint2D& a, const mrpt::math::TPoint2D& b)
	{
		return a.x * b.x + a.y * b.y;
	}
};

}  // namespace gvgmap::gvg
