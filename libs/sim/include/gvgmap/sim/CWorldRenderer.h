/* gvgmap: software renderer of the simulated pan-tilt camera. No GPU, no
 * OpenGL: textured planar quads (walls, floor, ceiling, landmarks) are
 * z-buffered and scan-line filled on the CPU, so it runs headless and
 * gives the same pixels everywhere. */
#pragma once

#include <gvgmap/sim/TWorld.h>
#include <mrpt/img/CImage.h>
#include <mrpt/img/TCamera.h>
#include <mrpt/img/TPixelCoord.h>
#include <mrpt/poses/CPose3D.h>

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace gvgmap::sim
{
/** Per-frame camera effects, on top of world.lighting. */
struct TFrameEffects
{
	double gain = 1;
	double offset = 0;          //!< grey levels added
	double noise_std = 2.0;     //!< [grey levels] additive Gaussian, 0 = none
	double motion_blur_px = 0;  //!< horizontal box blur length, if > 1
};

/** A landmark seen in a frame. */
struct TVisibleLandmark
{
	size_t index = 0;  //!< into world.landmarks
	std::string id;
	/** Projection of TLandmark::corners() (bottom-left, bottom-right,
	 * top-right, top-left), lens distortion included, even when outside
	 * the image. */
	std::array<mrpt::img::TPixelCoordf, 4> corners;
	/** Pixels where the landmark won the z-buffer inside the image, over
	 * the area of its whole projected quad (undistorted pixels). */
	double visible_fraction = 0;
};

struct TRenderedFrame
{
	mrpt::img::CImage image;  //!< CH_RGB, 8 bit, cam.ncols x cam.nrows
	/** Landmarks with visible_fraction > 0 and all four corners in front
	 * of the camera (Z > 0.05 m). */
	std::vector<TVisibleLandmark> landmarks;
};

/** Renders camera images of a TWorld.
 *
 * Camera convention (MRPT): `cameraPoseInWorld` is the pose of the optical
 * frame, +z along the optical axis, +x right and +y down in the image. A
 * camera at height 1.2 looking along world +x without tilt is
 * CPose3D(x, y, 1.2, -90deg, 0, -90deg). Pixel (u, v) = (fx X/Z + cx,
 * fy Y/Z + cy), u = column, integer coordinates at pixel centres (OpenCV's
 * pinhole model). Non-zero cam.dist (plumb_bob, OpenCV order k1 k2 p1 p2
 * k3 k4 k5 k6) distorts the image as cv::projectPoints maps points: the
 * ideal image is rendered on a canvas big enough for the distorted field
 * of view, then remapped with maps computed once per TCamera.
 *
 * Pixel value = clamp(fx.gain * lighting.gain * albedo * light + fx.offset
 * + lighting.offset), light = clamp(1 + lighting.gradient *
 * dot(P_xy, gradient_direction), 0.2, 2) at the 3D point P seen; then
 * Gaussian noise, then motion blur. Pixels seeing nothing are black.
 * lighting.frame_gain_std / frame_offset_std are not applied here: the
 * camera sensor draws them into TFrameEffects.
 *
 * Not thread-safe: render() reuses mutable per-frame buffers and caches
 * the distortion maps. Use one renderer per thread. */
class CWorldRenderer
{
public:
	/** Precomputes quads and textures (texture seeds: hashes of the wall
	 * index modulo 4 and of the landmark id, see textureSeed()). */
	explicit CWorldRenderer(const TWorld& world, int textureSize = 256);

	/** \param rng only seeds the noise (two draws per frame when
	 * fx.noise_std > 0; the Gaussian samples come from a fast table-based
	 * generator seeded by them, so same rng state = same image). \exception
	 * std::invalid_argument bad camera (zero size or focal length,
	 * kannala_brandt distortion). */
	TRenderedFrame render(
	    const mrpt::poses::CPose3D& cameraPoseInWorld,
	    const mrpt::img::TCamera& cam, const TFrameEffects& fx,
	    std::mt19937& rng) const;

	/** Analytic projection of a world point with cam (distortion
	 * included); false when Z <= 0.05 m in the camera frame. */
	static bool projectPoint(
	    const mrpt::poses::CPose3D& cameraPoseInWorld,
	    const mrpt::img::TCamera& cam, const mrpt::math::TPoint3D& pWorld,
	    mrpt::img::TPixelCoordf& pixel);

	/** Texture seeds: stable across platforms (FNV-1a, not std::hash). */
	static uint32_t textureSeed(size_t wallIndex);
	static uint32_t textureSeed(const std::string& landmarkId);

	size_t quadCount() const { return m_quads.size(); }

	/** Nearer than this a point is clipped away [m]. */
	static constexpr double kNearPlane = 0.05;

private:
	/** A parallelogram O + s U + t V, s, t in [0, 1]; texel coordinates
	 * (s * su + x0, t * sv + y0), tiled or clamped. */
	struct TQuad
	{
		std::array<double, 3> O, U, V;
		double su = 0, sv = 0, x0 = 0, y0 = 0;
		double l0 = 1, ls = 0, lt = 0;  //!< light = l0 + ls s + lt t
		bool tiled = true;
		bool frontOnly = false;   //!< landmarks: cull when seen from behind
		bool background = false;  //!< floor/ceiling: drawn last
		uint16_t id = 0;          //!< 1 + landmark index, 0 otherwise
		int tex = 0;              //!< index into m_textures
	};
	/** A tinted texture and its mip levels (square, power of two). */
	struct TLevel
	{
		const uint8_t* data = nullptr;
		int size = 0;
		size_t step = 0;
	};
	struct TTexture
	{
		std::vector<cv::Mat> mats;
		std::vector<TLevel> levels;  //!< point into mats
	};
	struct TLandmarkInfo
	{
		std::string id;
		std::array<mrpt::math::TPoint3D, 4> corners;
	};
	/** Everything that depends on the TCamera only. */
	struct TCameraCache
	{
		bool valid = false;
		uint32_t ncols = 0, nrows = 0;
		std::array<double, 4> K{};  //!< fx fy cx cy
		std::array<double, 8> dist{};
		bool distorted = false;
		int canvasW = 0, canvasH = 0;
		double ox = 0, oy = 0;  //!< canvas pixel = ideal pixel + (ox, oy)
		cv::Mat map1, map2;     //!< output pixel -> canvas pixel (remap)
		cv::Mat1b inside;       //!< canvas pixel lands inside the output image
	};

	void updateCameraCache(const mrpt::img::TCamera& cam) const;
	struct TFrameGeom;  //!< camera pose and canvas intrinsics of a frame
	void rasterize(const TQuad& q, const TFrameGeom& g) const;

	std::vector<TQuad> m_quads;
	std::vector<TTexture> m_textures;
	std::vector<TLandmarkInfo> m_landmarks;
	TLighting m_lighting;

	// Per-frame buffers (canvas size), reused between frames.
	mutable TCameraCache m_cam;
	mutable cv::Mat1f m_depth;  //!< 1/Z, 0 = nothing seen
	mutable cv::Mat3b m_albedo;
	mutable cv::Mat1f m_light;
	mutable cv::Mat_<uint16_t> m_ids;
	mutable cv::Mat3b m_ideal;
	mutable std::vector<std::pair<double, size_t>> m_order;
	mutable std::vector<double> m_counts;
	mutable bool m_useLight = false;
};

}  // namespace gvgmap::sim
