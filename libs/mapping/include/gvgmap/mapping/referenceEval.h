/* gvgmap: evaluation of a built map against a laser log with known poses
 * (the CARMEN "corrected" logs): the reference meet-points are the corridor
 * junctions of the occupancy grid built from the logged poses, found by the
 * grid-based Voronoi baseline (gridVoronoi.h: distance transform, thinning,
 * spur pruning), restricted to those within path_distance of the driven
 * path. Detected meet-points are the map's nodes of degree >= 3 at their
 * map pose; precision/recall use one-to-one matching within radius. */
#pragma once

#include <gvgmap/gvg/TGvgGraph.h>
#include <gvgmap/gvg/gridVoronoi.h>
#include <gvgmap/gvg/junctionMatching.h>
#include <gvgmap/gvg/referenceGrid.h>

#include <string>
#include <vector>

namespace gvgmap::mapping
{
struct TReferenceEvalOptions
{
	double radius = 1.0;         //!< [m] match radius (issue: 1.0 m)
	double path_distance = 1.5;  //!< [m] reference junctions near the path
	double resolution = 0.05;    //!< [m] reference grid cells
	gvg::TGridSkeletonOptions skeleton;
	gvg::TReferenceGridOptions grid;
};

struct TReferenceEval
{
	std::vector<mrpt::math::TPoint2D> reference;  //!< junctions near path
	std::vector<mrpt::math::TPoint2D> detected;   //!< map nodes, degree >= 3
	std::vector<mrpt::math::TPose2D> path;        //!< logged (true) poses
	/** Free cells of the reference grid next to a cell not free (walls and
	 * the edge of the seen space), for pictures. */
	std::vector<mrpt::math::TPoint2D> freeBorder;
	gvg::TMatchStats stats;
	size_t scans = 0;
	/** Scans left out: an impossible true pose or scan header. */
	size_t skippedScans = 0;
	/** The log is damaged: the reference is built from what was read
	 * before `error` (the reader's one-line message). */
	bool partial = false;
	std::string error;
};

/** Reads `logPath` (any input openInput() accepts whose scans carry a true
 * pose) and scores `map` against it; a damaged log is read up to the damage
 * (partial). Throws std::runtime_error when the log has no scans with
 * poses. */
TReferenceEval evaluateAgainstLog(
    const gvg::TGvgGraph& map, const std::string& logPath,
    const TReferenceEvalOptions& opts = {});

std::string evalToJson(const TReferenceEval& e, const TReferenceEvalOptions& o);

}  // namespace gvgmap::mapping
