/* gvgmap: a cheaper path for the circle events Boost.Polygon's Voronoi
 * builder cannot certify in double precision.
 *
 * Boost evaluates each circle event (the Voronoi vertex of three sites) in
 * doubles with a running error bound, and when the bound exceeds 64 ulps
 * it recomputes the event with big integers. On laser scans its bound is
 * 100-20000 ulps on every point-segment-segment event and on ~40 % of the
 * point-point-segment ones (README, Performance), so the big-integer path
 * took ~35 % of computeLocalGvg.
 *
 * Here that recomputation first refines Boost's double estimate with
 * Newton's method on the three tangency equations in long double (64-bit
 * mantissa), and bounds the result's error from the residuals' rounding
 * and the Jacobian's inverse. Accepted only when every component it must
 * recompute is certified within kMaxUlps double ulps of itself, or of the
 * sites' coordinates when it is nearer zero (Boost's own limit for its
 * double estimate is 64 ulps); otherwise, and for the other event kinds,
 * Boost's big-integer functor runs as before. 95-99 % of the events are
 * certified on real scans (x86-64); the local GVGs are the same to 1e-9 m.
 * Where long double is only a double, fewer are certified and more go
 * through Boost's big-integer path (the bound still holds).
 *
 * Plugged in through the builder's traits: TRefinedCircleTraits is Boost's
 * int32 traits under another name, and the big-integer circle functor of
 * voronoi_predicates<TRefinedCircleTraits> is specialised below. */
#pragma once

#include <boost/polygon/voronoi.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace gvgmap::gvg
{
struct TRefinedCircleTraits : boost::polygon::detail::voronoi_ctype_traits<int>
{
};

using TRefinedVoronoiBuilder =
    boost::polygon::voronoi_builder<int, TRefinedCircleTraits>;

namespace refined
{
using TSite = boost::polygon::detail::site_event<int>;
using TCircle = boost::polygon::detail::circle_event<double>;
using ld = long double;

// Accepted error of a recomputed component, in double ulps.
constexpr ld kMaxUlps = 8;

/** One condition on the circle: it passes through a point, touches a line
 * on the side `side` of its unit normal, or has its centre on the normal
 * of a line through a point of it. */
struct TConstraint
{
	enum TKind
	{
		Point,
		Line,
		Normal
	} kind = Point;
	ld px = 0, py = 0;  //!< the point, or a point of the line
	ld nx = 0, ny = 0;  //!< unit normal of the line
	ld side = 1;        //!< +1 / -1
	ld magnitude = 0;   //!< |coordinates| involved, for rounding bounds
};

inline TConstraint pointConstraint(const TSite& s)
{
	TConstraint c;
	c.px = s.x();
	c.py = s.y();
	c.magnitude = std::abs(c.px) + std::abs(c.py);
	return c;
}

/** The unit direction of segment site s. */
inline std::array<ld, 2> direction(const TSite& s)
{
	const ld dx = static_cast<ld>(s.x1()) - s.x0();
	const ld dy = static_cast<ld>(s.y1()) - s.y0();
	const ld len = std::sqrt(dx * dx + dy * dy);
	return {dx / len, dy / len};
}

/** The line of segment site s, on the side of the estimate (cx, cy). */
inline TConstraint lineConstraint(const TSite& s, ld cx, ld cy)
{
	TConstraint c;
	c.kind = TConstraint::Line;
	c.px = s.x0();
	c.py = s.y0();
	const auto u = direction(s);
	c.nx = -u[1];
	c.ny = u[0];
	c.side = (cx - c.px) * c.nx + (cy - c.py) * c.ny >= 0 ? 1 : -1;
	c.magnitude = std::abs(c.px) + std::abs(c.py);
	return c;
}

/** Whether point site p lies on the line of segment site s (exactly). */
inline bool onLine(const TSite& p, const TSite& s)
{
	const long long ax = static_cast<long long>(s.x1()) - s.x0();
	const long long ay = static_cast<long long>(s.y1()) - s.y0();
	return ax * (static_cast<long long>(p.y()) - s.y0()) ==
	       ay * (static_cast<long long>(p.x()) - s.x0());
}

/** A point of a segment's line that the circle passes through touches the
 * line there: its centre is on the normal through it. (Through the point
 * and touching the line, the two conditions share their gradient at the
 * solution, and Newton's Jacobian would be singular.) */
inline TConstraint normalConstraint(const TSite& p, const TSite& s)
{
	TConstraint c;
	c.kind = TConstraint::Normal;
	c.px = p.x();
	c.py = p.y();
	const auto u = direction(s);  // (C - p) is orthogonal to it
	c.nx = u[0];
	c.ny = u[1];
	c.magnitude = std::abs(c.px) + std::abs(c.py);
	return c;
}

/** Residual of x = (cx, cy, r) for c and its gradient. */
inline ld residual(
    const TConstraint& c, const std::array<ld, 3>& x, std::array<ld, 3>& grad)
{
	const ld dx = x[0] - c.px, dy = x[1] - c.py;
	switch (c.kind)
	{
		case TConstraint::Line:
			grad = {c.side * c.nx, c.side * c.ny, -1};
			return c.side * (dx * c.nx + dy * c.ny) - x[2];
		case TConstraint::Normal:
			grad = {c.nx, c.ny, 0};
			return dx * c.nx + dy * c.ny;
		default:
		{
			const ld d = std::sqrt(dx * dx + dy * dy);
			grad = {dx / d, dy / d, -1};
			return d - x[2];
		}
	}
}

/** Newton from the estimate `circle`; true and the refined circle when the
 * components asked for are certified (see file header). */
inline bool refine(
    const std::array<TConstraint, 3>& cs, TCircle& circle, bool wantX,
    bool wantY, bool wantLower)
{
	std::array<ld, 3> x{circle.x(), circle.y(), circle.lower_x() - circle.x()};
	if (!(x[2] > 0))
		return false;
	const ld eps = std::numeric_limits<ld>::epsilon();
	const ld scale = std::abs(x[0]) + std::abs(x[1]) + x[2];
	ld bound = 0, lastStep = 0;
	for (int it = 0; it < 4; it++)
	{
		std::array<std::array<ld, 3>, 3> J;
		std::array<ld, 3> F;
		ld rounding = 0;  // of the residuals
		for (int i = 0; i < 3; i++)
		{
			F[i] = residual(cs[i], x, J[i]);
			rounding = std::max(rounding, 8 * eps * (cs[i].magnitude + scale));
		}
		// Inverse by cofactors: the 3x3 system and its conditioning.
		const ld det = J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) -
		               J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
		               J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
		if (!(std::abs(det) > 1e-12L))
			return false;
		std::array<std::array<ld, 3>, 3> inv;
		for (int r = 0; r < 3; r++)
			for (int c = 0; c < 3; c++)
			{
				const int r1 = (c + 1) % 3, r2 = (c + 2) % 3;
				const int c1 = (r + 1) % 3, c2 = (r + 2) % 3;
				inv[r][c] =
				    (J[r1][c1] * J[r2][c2] - J[r1][c2] * J[r2][c1]) / det;
			}
		ld invNorm = 0;  // infinity norm
		std::array<ld, 3> step{};
		for (int r = 0; r < 3; r++)
		{
			ld row = 0;
			for (int c = 0; c < 3; c++)
			{
				step[r] -= inv[r][c] * F[c];
				row += std::abs(inv[r][c]);
			}
			invNorm = std::max(invNorm, row);
		}
		lastStep =
		    std::max({std::abs(step[0]), std::abs(step[1]), std::abs(step[2])});
		for (int k = 0; k < 3; k++)
			x[k] += step[k];
		// Twice the error the residuals' rounding leaves in the solution.
		bound = 2 * invNorm * rounding;
		if (lastStep <= bound)
			break;
	}
	// Not converged, or moved off the estimate (another root).
	if (!(lastStep <= bound) || !(x[2] > 0) ||
	    std::abs(x[0] - circle.x()) + std::abs(x[1] - circle.y()) >
	        1e-6L * scale)
		return false;
	// Each component asked for within kMaxUlps of its own size, or of the
	// sites' coordinates when it is nearer zero than they are (a centre
	// near the robot): absolute errors no larger than those Boost accepts
	// of its estimates elsewhere.
	const ld ulp = std::numeric_limits<double>::epsilon();
	const ld lower = x[0] + x[2];
	ld sites = 0;
	for (const auto& c : cs)
		sites = std::max(sites, c.magnitude);
	const auto certified = [&](ld v, ld err)
	{ return err <= kMaxUlps * ulp * std::max(std::abs(v), sites); };
	if ((wantX && !certified(x[0], bound + lastStep)) ||
	    (wantY && !certified(x[1], bound + lastStep)) ||
	    (wantLower && !certified(lower, 2 * (bound + lastStep))))
		return false;
	// Only what Boost would recompute: the rest keeps its estimate, as in
	// Boost's own path (the builder's near-ties then fall the same way).
	if (wantX)
		circle.x(static_cast<double>(x[0]));
	if (wantY)
		circle.y(static_cast<double>(x[1]));
	if (wantLower)
		circle.lower_x(static_cast<double>(lower));
	return true;
}

}  // namespace refined
}  // namespace gvgmap::gvg

namespace boost::polygon::detail
{
/** The big-integer circle functor of the refined traits: Newton first
 * (point-segment-segment, point-point-segment), Boost's own otherwise. */
template <>
template <>
class voronoi_predicates<gvgmap::gvg::TRefinedCircleTraits>::
    mp_circle_formation_functor<site_event<int>, circle_event<double>>
{
	using TSite = site_event<int>;
	using TCircle = circle_event<double>;
	using TExact = voronoi_predicates<
	    voronoi_ctype_traits<int>>::mp_circle_formation_functor<TSite, TCircle>;
	TExact m_exact;

public:
	void ppp(
	    const TSite& s1, const TSite& s2, const TSite& s3, TCircle& c,
	    bool rx = true, bool ry = true, bool rl = true)
	{
		m_exact.ppp(s1, s2, s3, c, rx, ry, rl);
	}
	void pps(
	    const TSite& s1, const TSite& s2, const TSite& s3, int segmentIndex,
	    TCircle& c, bool rx = true, bool ry = true, bool rl = true)
	{
		namespace r = gvgmap::gvg::refined;
		const double cx = c.x(), cy = c.y();
		const std::array<r::TConstraint, 3> cs{
		    r::onLine(s1, s3) ? r::normalConstraint(s1, s3)
		                      : r::pointConstraint(s1),
		    r::onLine(s2, s3) ? r::normalConstraint(s2, s3)
		                      : r::pointConstraint(s2),
		    r::lineConstraint(s3, cx, cy)};
		if (!r::refine(cs, c, rx, ry, rl))
			m_exact.pps(s1, s2, s3, segmentIndex, c, rx, ry, rl);
	}
	void pss(
	    const TSite& s1, const TSite& s2, const TSite& s3, int pointIndex,
	    TCircle& c, bool rx = true, bool ry = true, bool rl = true)
	{
		namespace r = gvgmap::gvg::refined;
		const double cx = c.x(), cy = c.y();
		// On both lines (their common end): a degenerate circle.
		const bool on2 = r::onLine(s1, s2), on3 = r::onLine(s1, s3);
		const std::array<r::TConstraint, 3> cs{
		    on2   ? r::normalConstraint(s1, s2)
		    : on3 ? r::normalConstraint(s1, s3)
		          : r::pointConstraint(s1),
		    r::lineConstraint(s2, cx, cy), r::lineConstraint(s3, cx, cy)};
		if (!(on2 && on3) && r::refine(cs, c, rx, ry, rl))
			return;
		m_exact.pss(s1, s2, s3, pointIndex, c, rx, ry, rl);
	}
	void sss(
	    const TSite& s1, const TSite& s2, const TSite& s3, TCircle& c,
	    bool rx = true, bool ry = true, bool rl = true)
	{
		m_exact.sss(s1, s2, s3, c, rx, ry, rl);
	}
};
}  // namespace boost::polygon::detail
