#include <gvgmap/sim/autoLandmarks.h>
#include <gvgmap/sim/freeSpace.h>

#include <cmath>
#include <random>

namespace gvgmap::sim
{
namespace
{
struct TKind
{
	TLandmarkType type;
	double width, height, elevation;
};
// Typical sizes [m]: width, height, height above the floor.
constexpr TKind kKinds[] = {
    {TLandmarkType::Poster, 0.7, 0.9, 1.1},
    {TLandmarkType::NoticeBoard, 1.2, 0.9, 1.0},
    {TLandmarkType::Cupboard, 1.0, 1.8, 0.0},
    {TLandmarkType::Window, 1.0, 1.0, 1.0},
    {TLandmarkType::Door, 0.9, 2.0, 0.0}};
}  // namespace

size_t placeLandmarksAutomatically(TWorld& world, const TAutoLandmarkOptions& o)
{
	const TWorldRaster raster = rasterizeWorld(world, 0.05, 1.0);
	const cv::Mat1b free =
	    reachableFree(raster, defaultFreePoint(world), o.robot_radius);
	std::mt19937 rng(o.seed);
	std::uniform_int_distribution<int> pickKind(0, 4);
	std::uniform_real_distribution<double> uni(0, 1);
	size_t added = 0;
	const auto walls = world.walls;  // landmarks never add walls, but be safe
	for (const auto& w : walls)
	{
		const mrpt::math::TPoint2D d = w.b - w.a;
		const double len = d.norm();
		if (len < o.min_wall_length)
			continue;
		const mrpt::math::TPoint2D u = d * (1.0 / len), n(-u.y, u.x);
		// Which side the robot sees: probe 0.1 m off the middle.
		const mrpt::math::TPoint2D mid = (w.a + w.b) * 0.5;
		const bool left = raster.maskAt(free, mid + n * 0.1);
		const bool right = raster.maskAt(free, mid - n * 0.1);
		if (left == right)
			continue;  // both (a thin wall) or none: skip
		const mrpt::math::TPoint2D facing = left ? n : n * -1.0;
		const int count = std::max(1, static_cast<int>(len / o.spacing));
		for (int k = 0; k < count; k++)
		{
			const TKind& kind = kKinds[pickKind(rng)];
			const double room = len - 2 * o.margin - kind.width;
			if (room < 0)
				continue;
			// Spread along the wall: one slot per landmark, jittered.
			const double slot = room / count;
			const double s0 = o.margin + slot * (k + uni(rng));
			const auto p = w.a + u * s0, q = w.a + u * (s0 + kind.width);
			TLandmark l;
			l.type = kind.type;
			l.id = std::string("auto_") + landmarkTypeName(kind.type) + "_" +
			       std::to_string(added);
			// An observer looks along -facing: their right is that turned by
			// -90 deg.
			const mrpt::math::TPoint2D rightDir(-facing.y, facing.x);
			const bool pq = (q - p).x * rightDir.x + (q - p).y * rightDir.y > 0;
			l.base_left = pq ? p : q;
			l.base_right = pq ? q : p;
			l.elevation = kind.elevation;
			l.height = kind.height;
			l.look.texture = landmarkTypeName(kind.type);
			l.look.color = {255, 255, 255};
			world.landmarks.push_back(l);
			added++;
		}
	}
	return added;
}

}  // namespace gvgmap::sim
