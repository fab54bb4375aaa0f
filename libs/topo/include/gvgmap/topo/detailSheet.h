/* gvgmap: close-ups of a map where it and its reference disagree. On a
 * whole building the top view is too small to see why a junction was
 * missed or found where the reference has none; a sheet of 6 m tiles
 * around each of them, at the top view's 5 cm per pixel, shows the walls,
 * the graph and the reference there side by side (gvgmap-eval
 * --details-png). */
#pragma once

#include <gvgmap/topo/render.h>

#include <string>
#include <vector>

namespace gvgmap::topo
{
/** One close-up: the map point it is centred on and its caption. */
struct TDetailTile
{
	mrpt::math::TPoint2D at;
	std::string caption;
};

struct TDetailSheetOptions
{
	double half_width_m = 3.0;  //!< each tile shows +-this around its point
	int tile_px = 300;          //!< tile side [px], caption band included
	int columns = 4;
};

/** One tile per reference point no match holds ("missed (x, y), map d m",
 * d to the nearest detected point) and per detected point no match holds
 * ("false (x, y), reference d m"), misses first.
 * `matches` are (detected index, reference index) pairs. */
std::vector<TDetailTile> disagreementTiles(
    const std::vector<mrpt::math::TPoint2D>& detected,
    const std::vector<mrpt::math::TPoint2D>& reference,
    const std::vector<std::pair<int, int>>& matches);

/** The tiles, in rows of `columns`, each cut from renderMapImage() drawn at
 * the resolution that fills a tile (2 cm per pixel by default; white
 * beyond the picture), captioned, with a cross at its point. No tiles: one
 * tile saying so. */
cv::Mat renderDetailSheet(
    const TMapRenderData& d, const std::vector<TDetailTile>& tiles,
    const TDetailSheetOptions& o = {});

}  // namespace gvgmap::topo
