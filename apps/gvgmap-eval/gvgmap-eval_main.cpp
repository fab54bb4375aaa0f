/* gvgmap-eval: scores a built map against a reference (see README): a log
 * with true poses (--reference-log) or a simulated world's exact GVG
 * (--gt ground_truth.json). */
#include <gvgmap/mapping/referenceEval.h>
#include <gvgmap/sim/groundTruthGvg.h>
#include <gvgmap/sim/truthEval.h>
#include <gvgmap/topo/CTopoMap.h>
#include <gvgmap/topo/detailSheet.h>
#include <gvgmap/topo/render.h>
#include <gvgmap/topo/textIo.h>
#include <mrpt/3rdparty/tclap/CmdLine.h>

#include "../common/memoryLimit.h"
#include "../common/parseCommandLine.h"

#include <iostream>
#include <stdexcept>

int main(int argc, char** argv)
{
	gvgmap::apps::applyMemoryBudget();  // a corrupt file: an error, not OOM
	TCLAP::CmdLine cmd(
	    "gvgmap-eval: meet-point precision/recall of a map", ' ', "0.1");
	TCLAP::ValueArg<std::string> argMap(
	    "m", "map", "map.gvgmap", true, "", "FILE", cmd);
	TCLAP::ValueArg<std::string> argLog(
	    "r", "reference-log",
	    "log with true poses (CARMEN corrected log); or use --gt", false, "",
	    "FILE", cmd);
	TCLAP::ValueArg<std::string> argGt(
	    "g", "gt", "ground_truth.json of a simulated run; or --reference-log",
	    false, "", "FILE", cmd);
	TCLAP::ValueArg<double> argRadius(
	    "", "radius",
	    "match radius [m] (default 1.0 with --reference-log, 0.5 with --gt)",
	    false, 1.0, "M", cmd);
	TCLAP::ValueArg<double> argPath(
	    "", "path-distance",
	    "reference junctions within this of the path [m] (--reference-log)",
	    false, 1.5, "M", cmd);
	TCLAP::ValueArg<std::string> argJson(
	    "j", "json", "write the metrics here", false, "", "OUT", cmd);
	TCLAP::ValueArg<std::string> argPng(
	    "", "png", "overlay picture", false, "", "OUT.png", cmd);
	TCLAP::ValueArg<std::string> argDetails(
	    "", "details-png", "close-ups of every missed and every false junction",
	    false, "", "OUT.png", cmd);
	if (const auto code =
	        gvgmap::apps::parseCommandLine(cmd, argc, argv, "gvgmap-eval"))
		return *code;
	if (argLog.isSet() == argGt.isSet())
	{
		std::cerr << "gvgmap-eval: give exactly one of --reference-log LOG "
		             "and --gt ground_truth.json\n";
		return 1;
	}
	if (argGt.isSet() && argPath.isSet())
	{
		std::cerr << "gvgmap-eval: --path-distance only applies to "
		             "--reference-log\n";
		return 1;
	}
	try
	{
		gvgmap::topo::CTopoMap map;
		map.loadFromFile(argMap.getValue());
		const auto graph = map.toGraph();
		gvgmap::topo::TMapRenderData r;
		r.graph = graph;
		std::string json;
		std::string partialError;  // a damaged reference log
		std::vector<gvgmap::topo::TDetailTile> details;
		if (argGt.isSet())
		{
			gvgmap::sim::TTruthScene scene;
			const auto truth =
			    gvgmap::sim::readGroundTruthGvg(argGt.getValue(), &scene);
			gvgmap::sim::TTruthEvalOptions o;
			o.radius = argRadius.isSet() ? argRadius.getValue() : 0.5;
			if (!(o.radius >= 0))
				throw std::invalid_argument("--radius must be >= 0");
			const auto ev = gvgmap::sim::evaluateAgainstTruth(graph, truth, o);
			json = gvgmap::sim::truthEvalToJson(ev, o);
			details =
			    gvgmap::sim::junctionDisagreements(graph, truth, ev.junctions);
			for (const auto& m : truth.meetPoints)
				r.referenceJunctions.push_back(m.position);
			for (const auto& e : truth.edges)
				r.referenceEdges.push_back(e.polyline);
			// The world's walls and the true path, to see the map in it.
			r.scanPoints = gvgmap::sim::sampleWalls(scene);
			r.truthTrajectory = scene.path;
			r.title =
			    "gvgmap-eval: squares / thin lines = true meet-points / edges";
		}
		else
		{
			gvgmap::mapping::TReferenceEvalOptions o;
			o.radius = argRadius.getValue();
			o.path_distance = argPath.getValue();
			const auto ev = gvgmap::mapping::evaluateAgainstLog(
			    graph, argLog.getValue(), o);
			json = gvgmap::mapping::evalToJson(ev, o);
			details = gvgmap::topo::disagreementTiles(
			    ev.detected, ev.reference, ev.stats.matches);
			if (ev.partial)
				partialError = ev.error;
			r.truthTrajectory = ev.path;
			r.referenceJunctions = ev.reference;
			r.scanPoints = ev.freeBorder;  // the reference grid's walls
			r.title = "gvgmap-eval: squares = reference junctions";
		}
		std::cout << json;
		if (argJson.isSet())
			gvgmap::topo::writeTextFileAtomically(
			    argJson.getValue(), [&](std::ostream& s) { s << json; });
		if (argPng.isSet())
			gvgmap::topo::writeMapPng(r, argPng.getValue());
		if (argDetails.isSet())
			gvgmap::topo::writePngAtomically(
			    gvgmap::topo::renderDetailSheet(r, details),
			    argDetails.getValue());
		if (!partialError.empty())
		{
			std::cerr << "gvgmap-eval: " << partialError
			          << " (scored against the reference read before it)\n";
			return 2;
		}
		return 0;
	}
	catch (const std::exception& e)
	{
		std::cerr << "gvgmap-eval: " << gvgmap::topo::oneLine(e.what()) << "\n";
		return 1;
	}
}
