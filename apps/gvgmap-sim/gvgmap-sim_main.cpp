/* gvgmap-sim: drives a simulated robot along waypoints in a world and
 * records what rawlog-grabber would, plus the ground truth (see README). */
#include <gvgmap/sim/autoLandmarks.h>
#include <gvgmap/sim/simRun.h>
#include <gvgmap/sim/worldLoader.h>
#include <gvgmap/topo/textIo.h>
#include <mrpt/3rdparty/tclap/CmdLine.h>

#include <mrpt/config/CConfigFile.h>
#include "../common/parseCommandLine.h"
#include "../common/writeConfigFile.h"

#include <csignal>
#include <filesystem>
#include <iostream>

int main(int argc, char** argv)
{
	TCLAP::CmdLine cmd(
	    "gvgmap-sim: simulated laser, odometry and pan-tilt camera in a world",
	    ' ', "0.1");
	TCLAP::ValueArg<std::string> argWorld(
	    "w", "world",
	    "world: .yaml, .png/.pgm (with --resolution), ROS map "
	    "YAML, .gridmap[.gz]",
	    false, "", "FILE", cmd);
	TCLAP::ValueArg<double> argRes(
	    "", "resolution", "[m/pixel] for image worlds", false, 0, "M", cmd);
	TCLAP::ValueArg<std::string> argPath(
	    "p", "path", "waypoint file (x y per line)", false, "", "FILE", cmd);
	TCLAP::ValueArg<std::string> argWp(
	    "", "waypoints", "waypoints \"x,y;x,y;...\"", false, "", "LIST", cmd);
	TCLAP::ValueArg<std::string> argOut(
	    "o", "out", "output folder", false, "", "DIR", cmd);
	TCLAP::ValueArg<unsigned> argSeed(
	    "s", "seed", "random seed (overrides the ini)", false, 1, "N", cmd);
	TCLAP::SwitchArg argNoCam("", "no-camera", "laser and odometry only", cmd);
	TCLAP::ValueArg<std::string> argCfg(
	    "c", "config", "ini file (config-ini/gvgmap-sim.ini)", false, "",
	    "FILE.ini", cmd);
	TCLAP::ValueArg<std::string> argLm(
	    "", "landmarks", "YAML file adding landmarks to the world", false, "",
	    "FILE", cmd);
	TCLAP::ValueArg<double> argAuto(
	    "", "auto-landmarks",
	    "place landmarks on straight walls, about one per M metres (seeded)",
	    false, 0, "M", cmd);
	TCLAP::ValueArg<double> argMaxTime(
	    "", "max-time", "[s] simulated time limit", false, 3600, "S", cmd);
	TCLAP::ValueArg<std::string> argDump(
	    "", "write-config", "write every option with its default and exit",
	    false, "", "FILE.ini", cmd);
	TCLAP::SwitchArg argQuiet("q", "quiet", "no progress on stderr", cmd);
	if (const auto code =
	        gvgmap::apps::parseCommandLine(cmd, argc, argv, "gvgmap-sim"))
		return *code;
	using namespace gvgmap;
	try
	{
		sim::TSimOptions opts;
		if (argDump.isSet())
		{
			apps::writeConfigFile(
			    argDump.getValue(),
			    "; gvgmap-sim configuration: every sensor and simulation "
			    "parameter, with its\n"
			    "; unit and default (the defaults: SICK LMS200 at 10 Hz, "
			    "640x480 pan-tilt\n"
			    "; camera at 5 Hz, differential-drive base with odometry "
			    "noise).\n"
			    "; Regenerate with: gvgmap-sim --write-config "
			    "config-ini/gvgmap-sim.ini\n"
			    "; Use with:       gvgmap-sim --world W --waypoints ... --out "
			    "DIR --config config-ini/gvgmap-sim.ini\n"
			    "; Hokuyo UTM-30LX-like laser: [laser] aperture_deg = 270, "
			    "beams = 1081,\n"
			    "; max_range = 30, range_std = 0.03, rate_hz = 40.\n"
			    "; Camera frames: robot -> laser pose -> T_sc -> pan, tilt -> "
			    "optical frame;\n"
			    "; CObservationImage::cameraPose records the whole chain (see "
			    "README).\n",
			    [&](mrpt::config::CConfigFileBase& c)
			    { opts.saveToConfigFile(c, ""); });
			return 0;
		}
		if (!argWorld.isSet() || !argOut.isSet())
			throw std::runtime_error("--world FILE and --out DIR are required");
		if (argPath.isSet() == argWp.isSet())
			throw std::runtime_error(
			    "give exactly one of --path FILE and --waypoints LIST");
		if (argCfg.isSet())
		{
			if (!std::filesystem::exists(argCfg.getValue()))
				throw std::runtime_error(
				    argCfg.getValue() + ": cannot open config file");
			try
			{
				opts.loadFromConfigFile(
				    mrpt::config::CConfigFile(argCfg.getValue()), "");
			}
			catch (const std::exception& e)
			{
				throw std::runtime_error(
				    argCfg.getValue() + ": " + topo::oneLine(e.what()));
			}
		}
		if (argSeed.isSet())
			opts.seed = argSeed.getValue();
		if (argNoCam.getValue())
			opts.camera_enabled = false;
		sim::TWorldLoadOptions lo;
		lo.resolution = argRes.getValue();
		lo.landmarks_file = argLm.getValue();
		sim::TWorld world = sim::loadWorld(argWorld.getValue(), lo);
		if (argAuto.isSet())
		{
			if (!(argAuto.getValue() > 0))
				throw std::runtime_error(
				    "--auto-landmarks: the spacing must be > 0");
			sim::TAutoLandmarkOptions ao;
			ao.spacing = argAuto.getValue();
			ao.seed = opts.seed;
			ao.robot_radius = opts.gvg.robot_radius;
			sim::placeLandmarksAutomatically(world, ao);
		}
		const auto waypoints = argPath.isSet()
		                           ? sim::loadPathFile(argPath.getValue())
		                           : sim::parseWaypoints(argWp.getValue());
		if (waypoints.size() < 2)
			throw std::runtime_error(
			    "--waypoints: at least 2 waypoints are needed");
		std::signal(SIGINT, [](int) { sim::simInterruptRequested = true; });
		std::signal(SIGTERM, [](int) { sim::simInterruptRequested = true; });
		const bool quiet = argQuiet.getValue();
		auto progress = [quiet](double t, double d, double f)
		{
			if (quiet)
				return;
			std::cerr << "\r[gvgmap-sim] t=" << static_cast<int>(t) << " s, "
			          << static_cast<int>(d * 10) / 10.0 << " m, "
			          << static_cast<int>(std::min(f, 1.0) * 100)
			          << "% of the path   " << std::flush;
		};
		const auto r = sim::runSimulation(
		    world, waypoints, opts, sim::TPurePursuitOptions(),
		    argMaxTime.getValue(), argOut.getValue(), progress);
		if (!quiet)
			std::cerr << "\n[gvgmap-sim] " << r.scans << " scans, " << r.images
			          << " images, " << r.distance << " m in " << r.simTime
			          << " s simulated (" << r.wallTime << " s), "
			          << r.collisions
			          << " collisions; true GVG: " << r.trueMeetPoints
			          << " meet-points, " << r.trueEdges
			          << " edges; outputs in " << argOut.getValue() << "\n";
		if (r.interrupted)
		{
			std::cerr
			    << "gvgmap-sim: interrupted; what was recorded is written\n";
			return 130;
		}
		if (!r.arrived)
		{
			std::cerr << "gvgmap-sim: the robot did not reach the last "
			             "waypoint within "
			          << argMaxTime.getValue() << " s (outputs written)\n";
			return 2;
		}
		if (r.collisions)
			std::cerr << "gvgmap-sim: warning: the path touches walls ("
			          << r.collisions << " contacts)\n";
		return 0;
	}
	catch (const std::exception& e)
	{
		std::cerr << "gvgmap-sim: " << topo::printable(topo::oneLine(e.what()))
		          << "\n";
		return 1;
	}
}
