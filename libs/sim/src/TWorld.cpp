#include <gvgmap/sim/TWorld.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace gvgmap::sim
{
namespace
{
constexpr const char* kLandmarkNames[] = {
    "poster", "door", "cupboard", "window", "notice_board"};
}

const char* landmarkTypeName(TLandmarkType t)
{
	return kLandmarkNames[static_cast<int>(t)];
}

TLandmarkType landmarkTypeFromName(const std::string& s)
{
	for (int i = 0; i < 5; i++)
		if (s == kLandmarkNames[i])
			return static_cast<TLandmarkType>(i);
	throw std::invalid_argument(
	    "unknown landmark type '" + s +
	    "' (poster, door, cupboard, window, notice_board)");
}

double TLandmark::width() const
{
	return (base_right - base_left).norm();
}

std::array<mrpt::math::TPoint3D, 4> TLandmark::corners() const
{
	const double z0 = elevation, z1 = elevation + height;
	return {
	    mrpt::math::TPoint3D(base_left.x, base_left.y, z0),
	    mrpt::math::TPoint3D(base_right.x, base_right.y, z0),
	    mrpt::math::TPoint3D(base_right.x, base_right.y, z1),
	    mrpt::math::TPoint3D(base_left.x, base_left.y, z1)};
}

mrpt::math::TPoint2D TLandmark::normal() const
{
	// Facing the wall, base_right is on the observer's right: the observer
	// (free side) is to the right of left->right.
	const auto d = base_right - base_left;
	const double n = d.norm();
	if (n <= 0)
		return {0, 0};
	return {d.y / n, -d.x / n};
}

void TWorld::updateBounds()
{
	const double inf = std::numeric_limits<double>::infinity();
	min_corner = {inf, inf};
	max_corner = {-inf, -inf};
	for (const auto& w : walls)
		for (const auto& p : {w.a, w.b})
		{
			min_corner.x = std::min(min_corner.x, p.x);
			min_corner.y = std::min(min_corner.y, p.y);
			max_corner.x = std::max(max_corner.x, p.x);
			max_corner.y = std::max(max_corner.y, p.y);
		}
	if (walls.empty())
		min_corner = max_corner = {0, 0};
}

}  // namespace gvgmap::sim
