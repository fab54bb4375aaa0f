/* gvgmap-build: rawlog or CARMEN log -> GVG map (see README). */
#include <gvgmap/mapping/CMapBuilderApp.h>
#include <gvgmap/topo/textIo.h>
#include <mrpt/3rdparty/tclap/CmdLine.h>

#include <mrpt/config/CConfigFile.h>
#include <mrpt/core/exceptions.h>
#include "../common/memoryLimit.h"
#include "../common/parseCommandLine.h"
#include "../common/writeConfigFile.h"

#include <csignal>
#include <filesystem>
#include <iostream>

int main(int argc, char** argv)
{
	gvgmap::apps::applyMemoryBudget();  // a corrupt file: an error, not OOM
	TCLAP::CmdLine cmd(
	    "gvgmap-build: GVG map from a rawlog or CARMEN log", ' ', "0.1");
	TCLAP::ValueArg<std::string> argIn(
	    "i", "input", "rawlog, .log or .log.gz", false, "", "FILE", cmd);
	TCLAP::ValueArg<std::string> argOut(
	    "o", "out", "output folder", false, "", "DIR", cmd);
	TCLAP::ValueArg<std::string> argDump(
	    "", "write-config", "write every option with its default and exit",
	    false, "", "FILE.ini", cmd);
	TCLAP::ValueArg<std::string> argCfg(
	    "c", "config", "ini file (config-ini/gvgmap-build.ini)", false, "",
	    "FILE.ini", cmd);
	TCLAP::SwitchArg argQuiet("q", "quiet", "no progress on stderr", cmd);
	if (const auto code =
	        gvgmap::apps::parseCommandLine(cmd, argc, argv, "gvgmap-build"))
		return *code;
	gvgmap::mapping::CMapBuilderApp app;
	app.quiet = argQuiet.getValue();
	try
	{
		if (argDump.isSet())
		{
			gvgmap::apps::writeConfigFile(
			    argDump.getValue(),
			    "; gvgmap-build configuration: every tunable, with its unit "
			    "and default.\n"
			    "; Regenerate with: gvgmap-build --write-config "
			    "config-ini/gvgmap-build.ini\n"
			    "; Use with:       gvgmap-build --input FILE --out DIR "
			    "--config config-ini/gvgmap-build.ini\n"
			    "; Sections follow the pipeline of the paper (section 2): scan "
			    "filter ->\n"
			    "; segmentation -> wall tracker -> events -> hypotheses -> "
			    "local GVG ->\n"
			    "; ICP odometry -> incremental GVG builder -> layout -> "
			    "outputs.\n",
			    [&](mrpt::config::CConfigFileBase& c)
			    { app.options.saveToConfigFile(c); });
			return 0;
		}
		if (!argIn.isSet() || !argOut.isSet())
			throw std::runtime_error("--input FILE and --out DIR are required");
		if (argCfg.isSet())
		{
			if (!std::filesystem::exists(argCfg.getValue()))
				throw std::runtime_error(
				    argCfg.getValue() + ": cannot open config file");
			app.options.loadFromConfigFile(
			    mrpt::config::CConfigFile(argCfg.getValue()));
		}
		std::signal(
		    SIGINT, [](int)
		    { gvgmap::mapping::CMapBuilderApp::interruptRequested = true; });
		std::signal(
		    SIGTERM, [](int)
		    { gvgmap::mapping::CMapBuilderApp::interruptRequested = true; });
		const auto r = app.run(argIn.getValue(), argOut.getValue());
		if (!app.quiet)
			std::cerr << "[gvgmap-build] " << r.graph.nodes.size()
			          << " meet-points, " << r.graph.edges.size() << " edges, "
			          << r.revisits << " re-visits, " << r.scans << " scans, "
			          << r.laserUsPerScanMedian << " us/scan; outputs in "
			          << argOut.getValue() << "\n";
		if (r.partial)
		{
			std::cerr << "gvgmap-build: " << gvgmap::topo::printable(r.error)
			          << " (partial map written)\n";
			return 2;
		}
		if (r.scans == 0)  // a readable file with nothing to map
		{
			std::cerr << "gvgmap-build: " << gvgmap::topo::printable(r.error)
			          << " (empty map written)\n";
			return 1;
		}
		return 0;
	}
	catch (const std::exception& e)
	{
		std::cerr << "gvgmap-build: "
		          << gvgmap::topo::printable(gvgmap::topo::oneLine(e.what()))
		          << "\n";
		return 1;
	}
}
