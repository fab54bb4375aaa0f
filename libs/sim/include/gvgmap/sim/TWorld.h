/* gvgmap: a simulated world. Everything is in the world frame (metres,
 * x right / y up as seen from above; z up from the floor). The laser only
 * sees `walls` (2D segments); the camera sees walls, floor, ceiling and
 * landmarks. YAML worlds and occupancy-grid worlds both end up here
 * (see worldLoader.h and share/gvgmap/worlds/README.md). */
#pragma once

#include <mrpt/img/TColor.h>
#include <mrpt/math/TPoint2D.h>
#include <mrpt/math/TPoint3D.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace gvgmap::sim
{
/** How a surface looks: a procedural texture name (see textures.h) tinted by
 * a colour, with the texture repeated every `scale` metres. */
struct TSurfaceLook
{
	std::string texture = "plain";
	mrpt::img::TColor color{200, 200, 200};
	double scale = 1.0;  //!< [m] texture tile size on the surface
};

/** A vertical wall piece: the laser sees the segment a-b; the camera sees
 * the rectangle from z=0 to z=height, from both sides. */
struct TWallSegment
{
	mrpt::math::TPoint2D a, b;
	double height = 2.5;
	TSurfaceLook look;
	/** What it came from ("wall 3", "obstacle 1", "door d2", "grid"), for
	 * messages and ground truth. */
	std::string source;
};

enum class TLandmarkType : uint8_t
{
	Poster = 0,
	Door,
	Cupboard,
	Window,
	NoticeBoard
};
const char* landmarkTypeName(TLandmarkType t);
/** Parses "poster", "door", ... ; throws std::invalid_argument otherwise. */
TLandmarkType landmarkTypeFromName(const std::string& s);

/** A planar rectangular landmark fixed on a wall. base_left/base_right are
 * the two bottom corners on the wall line, left and right as seen by an
 * observer facing the landmark (from the free side of the wall). */
struct TLandmark
{
	std::string id;
	TLandmarkType type = TLandmarkType::Poster;
	mrpt::math::TPoint2D base_left, base_right;
	double elevation = 1.0;  //!< [m] bottom edge above the floor
	double height = 0.8;     //!< [m]
	TSurfaceLook look;       //!< texture of the landmark face
	double width() const;
	/** World corners in the order bottom-left, bottom-right, top-right,
	 * top-left (as seen from the front). */
	std::array<mrpt::math::TPoint3D, 4> corners() const;
	/** Unit normal pointing out of the wall, into the free side. */
	mrpt::math::TPoint2D normal() const;
};

/** Illumination of one run: pixel = gain * albedo * light + offset, with
 * light = 1 + gradient * (distance along `gradient_direction` from the
 * world origin), clipped to [0.2, 2]. */
struct TLighting
{
	double gain = 1.0;
	double offset = 0.0;    //!< grey levels added
	double gradient = 0.0;  //!< [1/m]
	mrpt::math::TPoint2D gradient_direction{1, 0};
	/** Per-frame random change (std. dev.) of gain and offset: the
	 * "per-frame illumination changes" of real cameras. */
	double frame_gain_std = 0.03;
	double frame_offset_std = 3.0;
};

struct TWorld
{
	std::string name;
	std::string source_file;
	std::vector<TWallSegment> walls;
	std::vector<TLandmark> landmarks;
	TSurfaceLook floor{"tiles", {170, 160, 140}, 0.5};
	TSurfaceLook ceiling{"plain", {235, 235, 235}, 1.0};
	double ceiling_height = 2.6;  //!< [m]
	TLighting lighting;
	/** A point in the free space the robot lives in (where the ground truth
	 * GVG is kept and exploration may start). Optional for YAML worlds (the
	 * centre of the largest free region is used). */
	std::optional<mrpt::math::TPoint2D> free_point;
	/** Bounding box of all walls. */
	mrpt::math::TPoint2D min_corner, max_corner;
	void updateBounds();
};

}  // namespace gvgmap::sim
