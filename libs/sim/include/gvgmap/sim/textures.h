/* gvgmap: procedural textures of the simulated world, drawn by code (no
 * image files), so that worlds stay plain text and every run is
 * reproducible. Textures are near-white albedo: the surface colour comes
 * from the tint of TSurfaceLook (see CWorldRenderer). */
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace gvgmap::sim
{
/** Names accepted by makeTexture(). Surface textures ("plain", "tiles",
 * "concrete", "brick", "wood", "carpet") tile seamlessly; landmark textures
 * ("poster", "door", "cupboard", "window", "notice_board") are meant to be
 * stretched once over a landmark. */
const std::vector<std::string>& textureNames();

/** A size x size CV_8UC3 (BGR) texture. Deterministic for a given (name,
 * seed), on every platform (own random generator, no std distributions).
 * Posters differ clearly between seeds (colours, shapes, "POSTER <seed>").
 * \exception std::invalid_argument unknown name, or size < 16. */
cv::Mat makeTexture(const std::string& name, uint32_t seed, int size = 256);

/** Makes each (name, seed) texture once. References returned by get() stay
 * valid for the lifetime of the library. Not thread-safe. */
class CTextureLibrary
{
public:
	explicit CTextureLibrary(int size = 256) : m_size(size) {}
	const cv::Mat& get(const std::string& name, uint32_t seed);
	int size() const { return m_size; }
	size_t count() const { return m_cache.size(); }

private:
	int m_size;
	std::map<std::pair<std::string, uint32_t>, cv::Mat> m_cache;
};

}  // namespace gvgmap::sim
