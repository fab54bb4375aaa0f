#include <gvgmap/gvg/layout.h>
#include <gvgmap/sim/exploreRun.h>
#include <gvgmap/sim/freeSpace.h>
#include <gvgmap/sim/truthEval.h>
#include <gvgmap/topo/CTopoMap.h>
#include <gvgmap/topo/exporters.h>
#include <gvgmap/topo/render.h>
#include <gvgmap/topo/textIo.h>
#include <mrpt/system/CTicTac.h>

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <random>

namespace gvgmap::sim
{
using mrpt::math::TPoint2D;
using mrpt::math::TPose2D;

std::atomic<bool> exploreInterruptRequested{false};

bool CSimRobotInterface::nextScan(gvg::TRobotScan& out)
{
	while (m_session.robot().time() < m_maxTime)
	{
		if (exploreInterruptRequested)
			return false;
		const auto d = m_session.step(m_v, m_w);
		if (d.scan)
		{
			out.scan = d.scan;
			out.odometry = d.odometry->odometry.asTPose();
			out.time = m_session.robot().time();
			return true;
		}
	}
	return false;
}

TPose2D defaultStartPose(const TWorld& w, uint32_t seed, double robotRadius)
{
	const TWorldRaster r = rasterizeWorld(w, 0.05, 1.0);
	cv::Mat1b centres;
	// Keep 0.2 m more than the robot radius: a start pose not touching.
	reachableFree(r, defaultFreePoint(w), robotRadius + 0.2, &centres);
	std::vector<cv::Point> cells;
	cv::findNonZero(centres, cells);
	if (cells.empty())
		throw std::runtime_error(
		    w.source_file + ": no free cell for the robot");
	std::mt19937 rng(seed);
	const cv::Point c =
	    cells[std::uniform_int_distribution<size_t>(0, cells.size() - 1)(rng)];
	const TPoint2D p = r.cellCentre(c.x, c.y);
	const double yaw = std::uniform_real_distribution<double>(-M_PI, M_PI)(rng);
	return {p.x, p.y, yaw};
}

namespace
{
/** Cells the laser saw free (every other beam, up to 12 m). */
void markSeen(
    const TWorldRaster& r, cv::Mat1b& seen, const TPose2D& robot,
    const mrpt::obs::CObservation2DRangeScan& s)
{
	const auto sp = s.sensorPose;
	const TPose2D sensor = robot + TPose2D(sp.x(), sp.y(), sp.yaw());
	const size_t N = s.getScanSize();
	if (N < 2)
		return;
	const double step = s.aperture / (N - 1);
	for (size_t i = 0; i < N; i += 2)
	{
		const double range =
		    s.getScanRangeValidity(i) ? s.getScanRange(i) : s.maxRange;
		const double len = std::min<double>(range, 12.0);
		const double a =
		    sensor.phi + (s.rightToLeft ? -s.aperture / 2 + i * step
		                                : s.aperture / 2 - i * step);
		const double dx = std::cos(a), dy = std::sin(a);
		for (double t = 0; t < len; t += r.resolution * 0.7)
		{
			const cv::Point c =
			    r.cellOf({sensor.x + dx * t, sensor.y + dy * t});
			if (r.contains(c.x, c.y))
				seen(c.y, c.x) = 255;
		}
	}
}
/** coverage.png: the reachable free cells the laser saw (green) and those
 * it never saw (red), walls black, north up, one pixel per raster cell:
 * where the coverage ratio of report.json was lost. */
void writeCoveragePng(
    const TWorldRaster& r, const cv::Mat1b& reachable, const cv::Mat1b& seen,
    const std::string& path)
{
	cv::Mat3b img(r.rows(), r.cols(), cv::Vec3b(255, 255, 255));
	for (int row = 0; row < r.rows(); row++)
	{
		// Row 0 of the raster is its lowest y: flipped so that y is up.
		cv::Vec3b* out = img.ptr<cv::Vec3b>(r.rows() - 1 - row);
		for (int col = 0; col < r.cols(); col++)
		{
			if (r.occupied(row, col))
				out[col] = cv::Vec3b(0, 0, 0);
			else if (reachable(row, col))
				out[col] = seen(row, col) ? cv::Vec3b(150, 230, 150)
				                          : cv::Vec3b(40, 40, 230);
		}
	}
	std::vector<uchar> buf;
	if (!cv::imencode(".png", img, buf))
		throw std::runtime_error("PNG encoding failed for " + path);
	topo::writeTextFileAtomically(
	    path, [&](std::ostream& s)
	    { s.write(reinterpret_cast<const char*>(buf.data()), buf.size()); });
}
}  // namespace

TExploreResult runExploration(
    const TWorld& world, const TSimOptions& simOpts,
    const gvg::TExplorerOptions& exOpts, const TPose2D& start, double maxTime,
    const std::string& outDir,
    const std::function<void(double, size_t, size_t, double)>& progress,
    const std::function<void(const std::string&)>& logger)
{
	mrpt::system::CTicTac timer;
	TExploreResult res;
	CSimSession session(world, simOpts, start, outDir, "explore");
	CSimRobotInterface robot(session, maxTime);
	gvg::CGvgExplorer explorer(exOpts);
	explorer.logger = logger;

	// Coverage: free cells a 0.5 m wide robot can reach, seen by the laser.
	const TWorldRaster raster = rasterizeWorld(world, 0.05, 1.0);
	const cv::Mat1b reachable =
	    reachableFree(raster, defaultFreePoint(world), 0.25);
	cv::Mat1b seen = cv::Mat1b::zeros(reachable.size());

	gvg::TRobotScan scan;
	double nextProgress = 0;
	size_t n = 0;
	std::vector<TPose2D> truth;
	while (robot.nextScan(scan))
	{
		double v, w;
		explorer.step(scan, v, w);
		robot.setVelocity(v, w);
		truth.push_back(session.robot().truePose());
		if (n++ % 2 == 0)
			markSeen(raster, seen, truth.back(), *scan.scan);
		if (progress && scan.time >= nextProgress)
		{
			nextProgress += 5;
			progress(
			    scan.time, explorer.graph().nodes.size(),
			    explorer.remainingExits(), session.robot().distance());
		}
		if (explorer.done())
			break;
	}
	res.interrupted = exploreInterruptRequested;
	session.finish();

	gvg::TGvgGraph graph = explorer.graphWithOpenSpaces();
	// Loop closures spread the drift over the loops (map.json: mapPose).
	gvg::optimizeLayout(graph, exOpts.layout);
	res.remainingPaths = graph.countUnexploredExits();
	// The explorer stops when no unexplored exit is reachable; complete
	// means none is left at all.
	res.complete = explorer.done() && res.remainingPaths == 0;
	res.collisions = session.collisions();
	res.nodes = graph.nodes.size();
	res.edges = graph.edges.size();
	res.distance = session.robot().distance();
	res.simTime = session.robot().time();
	cv::Mat1b both;
	cv::bitwise_and(seen, reachable, both);
	const int total = cv::countNonZero(reachable);
	res.coverage =
	    total > 0 ? static_cast<double>(cv::countNonZero(both)) / total : 0;

	const std::string dir = outDir + "/";
	topo::CTopoMap::fromGraph(graph).saveToFile(dir + "map.gvgmap");
	topo::writeMapJson(graph, dir + "map.json");
	topo::writeMapGraph(graph, dir + "map.graph");
	topo::TMapRenderData render;
	render.graph = graph;
	render.trajectory = explorer.path();
	render.truthTrajectory = truth;
	for (const auto& m : session.trueGvg().meetPoints)
		render.referenceJunctions.push_back(m.position);
	for (const auto& e : session.trueGvg().edges)
		render.referenceEdges.push_back(e.polyline);
	for (const auto& wll : world.walls)
	{
		const double len = (wll.b - wll.a).norm();
		for (double t = 0; t <= len; t += 0.05)
			render.scanPoints.push_back(
			    wll.a + (wll.b - wll.a) * (len > 0 ? t / len : 0));
	}
	render.title =
	    "gvgmap-explore: " + world.name + " (squares: true meet-points)";
	topo::writeMapPng(render, dir + "map.png");
	writeCoveragePng(raster, reachable, seen, dir + "coverage.png");
	topo::writeMap3DScene(render, dir + "map.3Dscene");

	const TTruthEvalOptions eo;
	const auto ev = evaluateAgainstTruth(graph, session.trueGvg(), eo);
	res.evalJson = truthEvalToJson(ev, eo);
	res.wallTime = timer.Tac();
	using topo::jsonNumber;
	topo::writeTextFileAtomically(
	    dir + "report.json",
	    [&](std::ostream& s)
	    {
		    s << "{\n  \"world\": " << topo::jsonQuote(world.source_file)
		      << ",\n  \"complete\": " << (res.complete ? "true" : "false")
		      << ",\n  \"interrupted\": "
		      << (res.interrupted ? "true" : "false")
		      << ",\n  \"remaining_paths\": " << res.remainingPaths
		      << ",\n  \"collisions\": " << res.collisions
		      << ",\n  \"distance_m\": " << jsonNumber(res.distance)
		      << ",\n  \"sim_time_s\": " << jsonNumber(res.simTime)
		      << ",\n  \"wall_time_s\": " << jsonNumber(res.wallTime)
		      << ",\n  \"nodes\": " << res.nodes
		      << ",\n  \"edges\": " << res.edges
		      << ",\n  \"coverage\": " << jsonNumber(res.coverage)
		      << ",\n  \"start\": [" << jsonNumber(start.x) << ", "
		      << jsonNumber(start.y) << ", " << jsonNumber(start.phi) << "]"
		      << ",\n  \"eval\": " << res.evalJson << "\n}\n";
	    });
	return res;
}

}  // namespace gvgmap::sim
