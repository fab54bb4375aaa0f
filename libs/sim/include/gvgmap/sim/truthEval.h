/* gvgmap: scoring a built map against the exact GVG of a simulated world
 * (groundTruthGvg.h), gvgmap-eval --gt.
 *
 * Map nodes are taken at their mapPose: the simulator's odometry starts at
 * the true start pose, so the map frame is the world frame. Meet-points are
 * matched one-to-one, greedily by increasing distance within `radius`
 * (gvg::matchPoints), twice: all meet-points, and junctions only (degree
 * >= 3 on both sides). On the pairs of the first matching:
 *  - type accuracy in coarse classes (coarseMapType()): "t_junction",
 *    "crossing", "dead_end", "open_space", else by degree;
 *  - edges: a map edge (revisit edges included) is correct when its end
 *    nodes are matched to true meet-points u and v and the truth has an
 *    edge u-v not yet used (multi-edges count with multiplicity);
 *  - topology_equal: every node matched both ways and every edge correct
 *    both ways (equal edge multisets under the matching). */
#pragma once

#include <gvgmap/gvg/TGvgGraph.h>
#include <gvgmap/sim/groundTruthGvg.h>
#include <gvgmap/topo/detailSheet.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace gvgmap::sim
{
struct TTruthEvalOptions
{
	double radius = 0.5;  //!< [m] match radius
};

/** One point matching (map nodes vs true meet-points). */
struct TTruthPointStats
{
	size_t map_count = 0, truth_count = 0, matched = 0;
	double precision = 1.0;  //!< matched / map_count, 1 when none
	double recall = 1.0;     //!< matched / truth_count, 1 when none
	double f1 = 1.0;
	double median_error = 0, max_error = 0;  //!< [m] of the matches, 0: none
	/** (map node id, true meet-point id), by increasing distance. */
	std::vector<std::pair<uint32_t, uint32_t>> matches;
	std::vector<double> errors;  //!< [m] of each match
	std::vector<uint32_t> unmatched_map, unmatched_truth;  //!< ids, sorted
};

struct TTruthEval
{
	TTruthPointStats meetPoints;  //!< all nodes vs all true meet-points
	TTruthPointStats junctions;   //!< degree >= 3 on both sides
	/** The corridor junctions: the true junctions not typed "open_space"
	 * (clearance below the truth's open_space_clearance, 2 m: not inside a
	 * hall or a room, where the map may keep one open-space node instead
	 * of the room's own GVG). The matching of `junctions`, restricted on
	 * the truth side: truth_count, matched, recall, errors and
	 * unmatched_truth are those of the corridor junctions; map_count,
	 * precision and unmatched_map stay those of `junctions` (a map
	 * junction is correct when it matches any true junction). */
	TTruthPointStats corridorJunctions;

	size_t type_compared = 0;  //!< matched pairs (meetPoints)
	size_t type_correct = 0;   //!< of them, same coarse type
	double type_accuracy = 0;  //!< NaN (JSON null) when nothing matched

	size_t map_edges = 0, true_edges = 0, matched_edges = 0;
	double edge_precision = 1.0;  //!< matched / map_edges, 1 when none
	double edge_recall = 1.0;     //!< matched / true_edges, 1 when none
	std::vector<uint32_t> unmatched_map_edges, unmatched_true_edges;

	bool topology_equal = false;
};

/** Coarse class of a map node: TJunctionLeft/Right/End -> "t_junction",
 * Crossing -> "crossing", DeadEnd and ObstacleBlocking -> "dead_end",
 * OpenSpace -> "open_space", other types by degree (trueTypeForDegree()). */
std::string coarseMapType(const gvg::TMeetPoint& n);

TTruthEval evaluateAgainstTruth(
    const gvg::TGvgGraph& map, const TTrueGvg& truth,
    const TTruthEvalOptions& o = TTruthEvalOptions());

/** The metrics as a JSON object: "reference", "radius_m", "meet_points",
 * "junctions" and "corridor_junctions" ({"map", "truth", "matched",
 * "precision", "recall", "f1", "median_error_m", "max_error_m",
 * "unmatched_map", "unmatched_truth", "matches": [[map id, true id, error],
 * ...]}), "type_accuracy", "type_compared", "type_correct", "edges" ({"map",
 * "truth", "matched", "precision", "recall", "unmatched_map",
 * "unmatched_truth"}), "topology_equal". */
std::string truthEvalToJson(const TTruthEval& e, const TTruthEvalOptions& o);

/** Close-ups of the map nodes and true meet-points of `s` (the junctions,
 * say) that no match holds, for topo::renderDetailSheet(). */
std::vector<topo::TDetailTile> junctionDisagreements(
    const gvg::TGvgGraph& graph, const TTrueGvg& truth,
    const TTruthPointStats& s);

}  // namespace gvgmap::sim
