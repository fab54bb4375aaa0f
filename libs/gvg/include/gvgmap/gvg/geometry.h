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

}  // namespace gvgmap::gvg
