/* gvgmap-eval: scores a built map against a reference (see README). */
#include <gvgmap/mapping/referenceEval.h>
#include <gvgmap/topo/CTopoMap.h>
#include <gvgmap/topo/render.h>
#include <gvgmap/topo/textIo.h>
#include <mrpt/3rdparty/tclap/CmdLine.h>

#include <iostream>

int main(int argc, char** argv)
{
	TCLAP::CmdLine cmd(
	    "gvgmap-eval: meet-point precision/recall of a map", ' ', "0.1");
	TCLAP::ValueArg<std::string> argMap(
	    "m", "map", "map.gvgmap", true, "", "FILE", cmd);
	TCLAP::ValueArg<std::string> argLog(
	    "r", "reference-log", "log with true poses (CARMEN corrected log)",
	    true, "", "FILE", cmd);
	TCLAP::ValueArg<double> argRadius(
	    "", "radius", "match radius [m]", false, 1.0, "M", cmd);
	TCLAP::ValueArg<double> argPath(
	    "", "path-distance", "reference junctions within this of the path [m]",
	    false, 1.5, "M", cmd);
	TCLAP::ValueArg<std::string> argJson(
	    "j", "json", "write the metrics here", false, "", "OUT", cmd);
	TCLAP::ValueArg<std::string> argPng(
	    "", "png", "overlay picture", false, "", "OUT.png", cmd);
	try
	{
		cmd.parse(argc, argv);
	}
	catch (const TCLAP::ArgException& e)
	{
		std::cerr << "gvgmap-eval: " << e.error() << " (" << e.argId() << ")\n";
		return 1;
	}
	try
	{
		gvgmap::topo::CTopoMap map;
		map.loadFromFile(argMap.getValue());
		const auto graph = map.toGraph();
		gvgmap::mapping::TReferenceEvalOptions o;
		o.radius = argRadius.getValue();
		o.path_distance = argPath.getValue();
		const auto ev =
		    gvgmap::mapping::evaluateAgainstLog(graph, argLog.getValue(), o);
		const std::string json = gvgmap::mapping::evalToJson(ev, o);
		std::cout << json;
		if (argJson.isSet())
			gvgmap::topo::writeTextFileAtomically(
			    argJson.getValue(), [&](std::ostream& s) { s << json; });
		if (argPng.isSet())
		{
			gvgmap::topo::TMapRenderData r;
			r.graph = graph;
			r.truthTrajectory = ev.path;
			r.referenceJunctions = ev.reference;
			r.title = "gvgmap-eval: squares = reference junctions";
			gvgmap::topo::writeMapPng(r, argPng.getValue());
		}
		return 0;
	}
	catch (const std::exception& e)
	{
		std::cerr << "gvgmap-eval: " << gvgmap::topo::oneLine(e.what()) << "\n";
		return 1;
	}
}
