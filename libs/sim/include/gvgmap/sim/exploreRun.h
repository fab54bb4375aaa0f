/* gvgmap: what gvgmap-explore does, as a library call: the closed loop of
 * gvg::CGvgExplorer driving a CSimSession through the gvg::IRobot
 * interface, then every map output, the ground truth and report.json. */
#pragma once

#include <gvgmap/gvg/CGvgExplorer.h>
#include <gvgmap/sim/CSimSession.h>

#include <atomic>
#include <functional>
#include <optional>

namespace gvgmap::sim
{
/** The simulated robot behind gvg::IRobot: each nextScan() advances the
 * session with the last command until the laser gives a scan. */
class CSimRobotInterface : public gvg::IRobot
{
public:
	CSimRobotInterface(CSimSession& s, double maxTime)
	    : m_session(s), m_maxTime(maxTime)
	{
	}
	void setVelocity(double v, double w) override
	{
		m_v = v;
		m_w = w;
	}
	bool nextScan(gvg::TRobotScan& out) override;

private:
	CSimSession& m_session;
	double m_maxTime;
	double m_v = 0, m_w = 0;
};

struct TExploreResult
{
	bool complete = false, interrupted = false;
	size_t remainingPaths = 0, collisions = 0, nodes = 0, edges = 0;
	double distance = 0, simTime = 0, wallTime = 0;
	double coverage = 0;   //!< fraction of reachable free cells the laser saw
	std::string evalJson;  //!< gvgmap-eval --gt metrics
};

extern std::atomic<bool> exploreInterruptRequested;

/** Default start: a free cell a 0.25 m robot can stand on, drawn from the
 * seed among those reachable from the world's free point; random yaw. */
mrpt::math::TPose2D defaultStartPose(
    const TWorld& w, uint32_t seed, double robotRadius);

/** progress(simTime, nodes, remainingExits, distance) about once per
 * simulated 5 s. */
TExploreResult runExploration(
    const TWorld& world, const TSimOptions& simOpts,
    const gvg::TExplorerOptions& explorerOpts, const mrpt::math::TPose2D& start,
    double maxTime, const std::string& outDir,
    const std::function<void(double, size_t, size_t, double)>& progress = {},
    const std::function<void(const std::string&)>& logger = {});

}  // namespace gvgmap::sim
