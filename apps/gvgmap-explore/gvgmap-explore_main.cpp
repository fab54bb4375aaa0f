/* gvgmap-explore: the robot explores a simulated world along its GVG until
 * no unexplored path remains (see README). */
#include <gvgmap/sim/exploreRun.h>
#include <gvgmap/sim/worldLoader.h>
#include <gvgmap/topo/textIo.h>
#include <mrpt/3rdparty/tclap/CmdLine.h>

#include <mrpt/config/CConfigFile.h>
#include "../common/parseCommandLine.h"
#include "../common/writeConfigFile.h"

#include <csignal>
#include <filesystem>
#include <iostream>
#include <sstream>

int main(int argc, char** argv)
{
	TCLAP::CmdLine cmd(
	    "gvgmap-explore: closed-loop GVG exploration of a simulated world", ' ',
	    "0.1");
	TCLAP::ValueArg<std::string> argWorld(
	    "w", "world",
	    "world: .yaml, .png/.pgm (with --resolution), ROS map YAML, "
	    ".gridmap[.gz]",
	    false, "", "FILE", cmd);
	TCLAP::ValueArg<double> argRes(
	    "", "resolution", "[m/pixel] for image worlds", false, 0, "M", cmd);
	TCLAP::ValueArg<std::string> argOut(
	    "o", "out", "output folder", false, "", "DIR", cmd);
	TCLAP::ValueArg<std::string> argStart(
	    "", "start",
	    "start pose x,y,yaw [m, m, rad] (default: drawn from the seed)", false,
	    "", "X,Y,YAW", cmd);
	TCLAP::ValueArg<unsigned> argSeed(
	    "s", "seed", "random seed", false, 1, "N", cmd);
	TCLAP::SwitchArg argNoCam("", "no-camera", "laser and odometry only", cmd);
	TCLAP::ValueArg<double> argMaxTime(
	    "", "max-time", "[s] simulated time limit", false, 10000, "S", cmd);
	TCLAP::ValueArg<std::string> argCfg(
	    "c", "config", "ini file (config-ini/gvgmap-explore.ini)", false, "",
	    "FILE.ini", cmd);
	TCLAP::ValueArg<std::string> argDump(
	    "", "write-config", "write every option with its default and exit",
	    false, "", "FILE.ini", cmd);
	TCLAP::SwitchArg argQuiet("q", "quiet", "no progress on stderr", cmd);
	TCLAP::SwitchArg argVerbose(
	    "v", "verbose", "print every exploration decision", cmd);
	if (const auto code =
	        gvgmap::apps::parseCommandLine(cmd, argc, argv, "gvgmap-explore"))
		return *code;
	using namespace gvgmap;
	try
	{
		sim::TSimOptions simOpts;
		gvg::TExplorerOptions exOpts;
		if (argDump.isSet())
		{
			apps::writeConfigFile(
			    argDump.getValue(),
			    "; gvgmap-explore configuration: the simulator (as "
			    "gvgmap-sim.ini) and the\n"
			    "; exploration loop ([explorer], plus its own [scan_filter], "
			    "[segmentation]\n"
			    "; and [local_gvg] sections), every key with its unit and "
			    "default.\n"
			    "; Regenerate with: gvgmap-explore --write-config "
			    "config-ini/gvgmap-explore.ini\n"
			    "; Use with:       gvgmap-explore --world W --out DIR --config "
			    "config-ini/gvgmap-explore.ini\n",
			    [&](mrpt::config::CConfigFileBase& c)
			    {
				    simOpts.saveToConfigFile(c, "");
				    exOpts.saveToConfigFile(c, "explorer");
			    });
			return 0;
		}
		if (!argWorld.isSet() || !argOut.isSet())
			throw std::runtime_error("--world FILE and --out DIR are required");
		if (argCfg.isSet())
		{
			if (!std::filesystem::exists(argCfg.getValue()))
				throw std::runtime_error(
				    argCfg.getValue() + ": cannot open config file");
			try
			{
				const mrpt::config::CConfigFile cfg(argCfg.getValue());
				simOpts.loadFromConfigFile(cfg, "");
				exOpts.loadFromConfigFile(cfg, "explorer");
			}
			catch (const std::exception& e)
			{
				throw std::runtime_error(
				    argCfg.getValue() + ": " + topo::oneLine(e.what()));
			}
		}
		if (argSeed.isSet())
			simOpts.seed = argSeed.getValue();
		if (argNoCam.getValue())
			simOpts.camera_enabled = false;
		sim::TWorldLoadOptions lo;
		lo.resolution = argRes.getValue();
		const sim::TWorld world = sim::loadWorld(argWorld.getValue(), lo);
		mrpt::math::TPose2D start;
		if (argStart.isSet())
		{
			std::istringstream is(argStart.getValue());
			char c1 = 0, c2 = 0;
			if (!(is >> start.x >> c1 >> start.y >> c2 >> start.phi) ||
			    c1 != ',' || c2 != ',')
				throw std::runtime_error(
				    "--start: expected x,y,yaw, got '" + argStart.getValue() +
				    "'");
		}
		else
			start = sim::defaultStartPose(
			    world, simOpts.seed, simOpts.robot.radius);
		std::signal(SIGINT, [](int) { sim::exploreInterruptRequested = true; });
		std::signal(
		    SIGTERM, [](int) { sim::exploreInterruptRequested = true; });
		const bool quiet = argQuiet.getValue();
		auto progress = [quiet](double t, size_t nodes, size_t exits, double d)
		{
			if (quiet)
				return;
			std::cerr << "\r[gvgmap-explore] t=" << static_cast<int>(t)
			          << " s, " << nodes << " nodes, " << exits
			          << " unexplored exits, " << static_cast<int>(d) << " m   "
			          << std::flush;
		};
		std::function<void(const std::string&)> logger;
		if (argVerbose.getValue())
			logger = [](const std::string& l)
			{ std::cerr << "\n[gvgmap-explore] " << l; };
		const auto r = sim::runExploration(
		    world, simOpts, exOpts, start, argMaxTime.getValue(),
		    argOut.getValue(), progress, logger);
		if (!quiet)
			std::cerr << "\n[gvgmap-explore] "
			          << (r.complete ? "complete" : "NOT complete") << ": "
			          << r.nodes << " nodes, " << r.edges << " edges, "
			          << r.remainingPaths << " unexplored exits, "
			          << r.collisions << " collisions, " << r.distance
			          << " m in " << r.simTime << " s (" << r.wallTime
			          << " s), coverage " << r.coverage << "; outputs in "
			          << argOut.getValue() << "\n";
		if (r.interrupted)
		{
			std::cerr << "gvgmap-explore: interrupted; what was recorded is "
			             "written\n";
			return 130;
		}
		return r.complete ? 0 : 2;
	}
	catch (const std::exception& e)
	{
		std::cerr << "gvgmap-explore: "
		          << topo::printable(topo::oneLine(e.what())) << "\n";
		return 1;
	}
}
