/* gvgmap: loading simulated worlds.
 *  - YAML worlds (format in share/gvgmap/worlds/README.md), parsed with
 *    mrpt::containers::yaml;
 *  - occupancy grids: PNG/PGM images (with a resolution; pixels above 250
 *    are free, everything else an obstacle), ROS map_server YAML, MRPT
 *    .gridmap(.gz) (cells with p(free) > 0.65 are free).
 * Grid worlds use ROS map_server's frame with origin [0,0,0]: (0,0) is the
 * lower-left corner of the image, x right, y up (ROS YAML and .gridmap
 * files carry their own origin). Their walls are the boundaries between
 * obstacle and free cells, merged into maximal straight runs: exact for
 * the grid, and never overlapping (the segment Voronoi needs that).
 * Errors throw std::runtime_error "FILE: where: what". */
#pragma once

#include <gvgmap/sim/TWorld.h>
#include <opencv2/core/mat.hpp>

#include <string>

namespace gvgmap::sim
{
struct TWorldLoadOptions
{
	/** [m/pixel] required for PNG/PGM worlds, ignored otherwise */
	double resolution = 0;
	/** Walls of grid worlds */
	double grid_wall_height = 2.5;
	TSurfaceLook grid_wall_look{"concrete", {205, 200, 190}, 1.0};
	/** Optional YAML side file adding landmarks (and lighting, textures) to
	 * any world: same keys as a YAML world's `landmarks` section. */
	std::string landmarks_file;
};

/** Dispatches on the extension: .yaml/.yml (a gvgmap world, or a ROS
 * map_server YAML when it has an `image:` key), .png/.pgm, .gridmap(.gz). */
TWorld loadWorld(const std::string& file, const TWorldLoadOptions& opts = {});

TWorld loadYamlWorld(const std::string& file);

/** obstacle: 255 = obstacle, 0 = free; row 0 is the top of the map (image
 * order); origin = world coordinates of the lower-left corner. */
TWorld worldFromObstacleMask(
    const cv::Mat& obstacle, double resolution,
    const mrpt::math::TPoint2D& origin, const TWorldLoadOptions& opts);

/** Adds the `landmarks:` (and optional `lighting:`) of a YAML file. */
void addYamlLandmarks(TWorld& world, const std::string& file);

}  // namespace gvgmap::sim
