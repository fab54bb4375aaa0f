/* gvgmap: what gvgmap-sim does, as a library call: drive the robot along
 * waypoints with pure pursuit through a CSimSession, until it arrives,
 * max_time passes or an interrupt is requested. */
#pragma once

#include <gvgmap/sim/CPurePursuit.h>
#include <gvgmap/sim/CSimSession.h>

#include <atomic>
#include <functional>

namespace gvgmap::sim
{
struct TSimRunResult
{
	bool arrived = false;
	bool interrupted = false;
	size_t scans = 0, images = 0, collisions = 0;
	double distance = 0, simTime = 0, wallTime = 0;
	size_t trueMeetPoints = 0, trueEdges = 0;
};

/** Set from a signal handler: the run stops, outputs are still written. */
extern std::atomic<bool> simInterruptRequested;

/** progress(simTime, distance, fractionOfPath) is called about once per
 * simulated second. */
TSimRunResult runSimulation(
    const TWorld& world, const std::vector<mrpt::math::TPoint2D>& waypoints,
    const TSimOptions& opts, const TPurePursuitOptions& pp, double maxTime,
    const std::string& outDir,
    const std::function<void(double, double, double)>& progress = {});

}  // namespace gvgmap::sim
