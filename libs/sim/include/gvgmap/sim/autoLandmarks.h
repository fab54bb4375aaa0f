/* gvgmap: landmarks placed automatically on the straight walls of a world
 * (for occupancy-grid worlds, which come without any), from a seed. */
#pragma once

#include <gvgmap/sim/TWorld.h>

#include <cstdint>

namespace gvgmap::sim
{
struct TAutoLandmarkOptions
{
	double spacing = 6.0;  //!< [m] about one landmark per this much wall
	double min_wall_length = 1.6;  //!< [m] shorter walls get none
	double margin = 0.2;           //!< [m] kept free at both ends of a wall
	double robot_radius = 0.3;     //!< [m] only walls facing the robot's space
	uint32_t seed = 1;
};

/** Adds landmarks (ids "auto_<type>_<n>") on walls that face the free space
 * reachable from defaultFreePoint(world), turned towards it. Types, sizes
 * and positions are drawn from the seed. Returns how many were added. */
size_t placeLandmarksAutomatically(
    TWorld& world, const TAutoLandmarkOptions& o);

}  // namespace gvgmap::sim
