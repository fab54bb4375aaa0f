/* gvgmap: the way back over where the robot has been. Each pose of its
 * driven path is a place its footprint fitted, so a chain of them is a way
 * out of a pocket of clutter that a grid, its walls a cell thick, may show
 * closed. */
#pragma once

#include <mrpt/math/TPoint2D.h>
#include <mrpt/math/TPose2D.h>

#include <vector>

namespace gvgmap::gvg
{
/** The shortest way over the trail (its poses linked when nearer than
 * `link` [m]) from its point nearest to `from` to its point nearest to
 * `to`, as the trail points to drive through. Empty when `from` or `to` is
 * `near` [m] or farther from the trail, or the two are not linked. */
std::vector<mrpt::math::TPoint2D> wayBackOverTrail(
    const std::vector<mrpt::math::TPose2D>& trail,
    const mrpt::math::TPoint2D& from, const mrpt::math::TPoint2D& to,
    double link = 0.15, double near = 0.15);

}  // namespace gvgmap::gvg
