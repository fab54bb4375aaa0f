#include <gvgmap/sim/simRun.h>
#include <mrpt/system/CTicTac.h>

namespace gvgmap::sim
{
std::atomic<bool> simInterruptRequested{false};

TSimRunResult runSimulation(
    const TWorld& world, const std::vector<mrpt::math::TPoint2D>& waypoints,
    const TSimOptions& opts, const TPurePursuitOptions& pp, double maxTime,
    const std::string& outDir,
    const std::function<void(double, double, double)>& progress)
{
	mrpt::system::CTicTac timer;
	TPurePursuitOptions ppo = pp;
	ppo.max_v = std::min(ppo.max_v, opts.robot.max_v);
	ppo.max_w = std::min(ppo.max_w, opts.robot.max_w);
	CPurePursuit follower(waypoints, ppo);
	const mrpt::math::TPose2D start(
	    waypoints.front().x, waypoints.front().y, follower.initialHeading());
	CSimSession session(world, opts, start, outDir);
	TSimRunResult r;
	double nextProgress = 1.0;
	while (!follower.arrived() && session.robot().time() < maxTime)
	{
		if (simInterruptRequested)
		{
			r.interrupted = true;
			break;
		}
		double v, w;
		follower.command(session.robot().truePose(), v, w);
		session.step(v, w);
		if (progress && session.robot().time() >= nextProgress)
		{
			nextProgress += 1.0;
			progress(
			    session.robot().time(), session.robot().distance(),
			    session.robot().distance() / follower.pathLength());
		}
	}
	session.finish();
	r.arrived = follower.arrived();
	r.scans = session.scans();
	r.images = session.images();
	r.collisions = session.collisions();
	r.distance = session.robot().distance();
	r.simTime = session.robot().time();
	r.trueMeetPoints = session.trueGvg().meetPoints.size();
	r.trueEdges = session.trueGvg().edges.size();
	r.wallTime = timer.Tac();
	return r;
}

}  // namespace gvgmap::sim
