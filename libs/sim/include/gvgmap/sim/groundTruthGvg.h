/* gvgmap: the exact GVG of a simulated world, the ground truth a built map
 * is scored against (gvgmap-eval --gt, truthEval.h).
 *
 * computeGroundTruthGvg():
 *  1. walls -> Voronoi sites: metres to integer 0.1 mm, end points closer
 *     than snap_distance made one point, walls split where they cross or
 *     where an end point touches another wall (T contact, collinear overlap)
 *     and duplicates removed, since Boost.Polygon requires segments that
 *     meet only at end points;
 *  2. the segment Voronoi diagram of all walls (Boost.Polygon); only primary
 *     edges (a wall and its own end point do not make a GVG branch);
 *     parabolic edges are discretised every sample_step;
 *  3. kept: the points with clearance >= robot_radius (an edge is cut where
 *     its clearance drops below) inside the area the robot can reach from
 *     defaultFreePoint() (freeSpace.h: reachableFree at raster_resolution);
 *     this removes the outside of the building, the inside of obstacles and
 *     what lies beyond gaps narrower than the robot;
 *  4. spurs pruned, repeatedly: a leaf branch (up to the first vertex of
 *     degree >= 3) shorter than spur_length, or shorter than
 *     spur_clearance_ratio x its clearance drop (a branch into a 90 deg
 *     corner loses 1/sqrt(2) m of clearance per metre; a corridor keeps it);
 *  5. vertices of degree >= 3 joined by a path shorter than merge_distance
 *     are one meet-point (a symmetric crossing gives several coincident
 *     Voronoi vertices), at the member with the largest clearance;
 *  6. meet-points are the vertices of degree != 2; chains of degree-2
 *     vertices between them become edges. Degree 1 is a dead end: at a
 *     closed corridor end, the point equidistant to both side walls and the
 *     end wall (the spurs into its corners are pruned).
 * A cycle with no vertex of degree != 2 (a ring corridor with no junction)
 * is one meet-point of degree 2, type "loop", at its point of largest
 * clearance, with a self edge (from == to) going around the ring. An
 * isolated point (a square room: all four spurs pruned) has degree 0, type
 * "isolated".
 *
 * Meet-points are numbered by increasing x then y, edges by (from, to,
 * length) with from <= to. Positions in the world frame [m]. */
#pragma once

#include <gvgmap/sim/TWorld.h>
#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/math/TPoint2D.h>
#include <mrpt/math/TPose2D.h>

#include <cstdint>
#include <string>
#include <vector>

namespace gvgmap::sim
{
struct TTrueMeetPoint
{
	uint32_t id = 0;
	mrpt::math::TPoint2D position;
	uint32_t degree = 0;   //!< number of GVG branches (a self edge counts 2)
	double clearance = 0;  //!< distance to the nearest wall [m]
	/** "dead_end" (degree 1), "t_junction" (3), "crossing" (4),
	 * "open_space" (degree >= 5 or clearance >= open_space_clearance),
	 * "loop" (degree 2, see above), "isolated" (degree 0). */
	std::string type;
};

struct TTrueEdge
{
	uint32_t id = 0;
	uint32_t from = 0, to = 0;  //!< meet-point ids, from <= to
	double length = 0;          //!< along the polyline [m]
	double min_clearance = 0;   //!< [m]
	/** World frame, from the `from` meet-point to the `to` one. */
	std::vector<mrpt::math::TPoint2D> polyline;
};

struct TTrueGvg
{
	std::vector<TTrueMeetPoint> meetPoints;  //!< index == id
	std::vector<TTrueEdge> edges;            //!< index == id
	mrpt::math::TPoint2D freePoint;          //!< where reachability started
	double robotRadius = 0;                  //!< [m] as computed
	/** Problems met (wall pieces dropped because they still overlapped
	 * after splitting, no reachable free space...). */
	std::vector<std::string> warnings;
};

struct TTrueGvgOptions : public mrpt::config::CLoadableOptions
{
	/** [m] GVG points with less clearance are not the robot's GVG: cut. */
	double robot_radius = 0.3;
	/** [m] prune leaf branches shorter than this. */
	double spur_length = 0.5;
	/** Prune leaf branches shorter than this x their clearance drop. */
	double spur_clearance_ratio = 3.0;
	/** [m] junction vertices joined by a shorter path are one meet-point. */
	double merge_distance = 0.3;
	/** [m] a meet-point with this clearance is "open_space". */
	double open_space_clearance = 2.0;
	/** [m] discretisation of Voronoi edges (clearance checks, polylines). */
	double sample_step = 0.05;
	/** [m] cells of the reachability raster. */
	double raster_resolution = 0.05;
	/** [m] wall end points closer than this are the same point. */
	double snap_distance = 0.001;

	void loadFromConfigFile(
	    const mrpt::config::CConfigFileBase& c,
	    const std::string& section) override;
	void saveToConfigFile(
	    mrpt::config::CConfigFileBase& c,
	    const std::string& section) const override;
};

/** The exact GVG of the world's walls as seen by a robot of
 * o.robot_radius starting at defaultFreePoint(world) (see above). */
TTrueGvg computeGroundTruthGvg(
    const TWorld& world, const TTrueGvgOptions& o = TTrueGvgOptions());

/** The type name for a degree (ignoring clearance): 0 "isolated",
 * 1 "dead_end", 2 "loop", 3 "t_junction", 4 "crossing", >= 5 "open_space". */
std::string trueTypeForDegree(uint32_t degree);

/** {"meet_points": [{"id","x","y","type","degree","clearance"}, ...],
 *  "edges": [{"id","from","to","length","min_clearance",
 *             "polyline": [[x,y], ...]}, ...],
 *  "free_point": [x,y], "robot_radius": m, "warnings": [...]}
 * (one JSON object; ground_truth.json holds it under the key "gvg"). */
std::string trueGvgToJson(const TTrueGvg& g);

/** What a picture of a simulated run shows besides the GVG: the world's
 * walls ("world.walls": [[ax, ay, bx, by], ...]) and the true robot path
 * ("poses": [{"x", "y", "yaw", ...}, ...]) of a ground_truth.json. Either
 * is empty when the file has none (walls: files written before 2026-12-22). */
struct TTruthScene
{
	std::vector<std::pair<mrpt::math::TPoint2D, mrpt::math::TPoint2D>> walls;
	std::vector<mrpt::math::TPose2D> path;
};

/** Reads the "gvg" object of a ground_truth.json (as trueGvgToJson()
 * writes it), and with `scene` its walls and true path, in one parse.
 * "free_point", "robot_radius" and "warnings" are optional.
 * \exception std::runtime_error "FILE: reason", the reason naming the
 * missing or bad key (e.g. "gvg.meet_points[2].x: missing"). */
TTrueGvg readGroundTruthGvg(
    const std::string& groundTruthJsonFile, TTruthScene* scene = nullptr);

/** Points every `step` metres along the walls (both ends included): the
 * walls drawn as laser points. */
std::vector<mrpt::math::TPoint2D> sampleWalls(
    const TTruthScene& scene, double step = 0.05);

}  // namespace gvgmap::sim
