/* gvgmap: frontiers of the seen free space (Yamauchi 1997), the fallback
 * of the GVG exploration: when no exit of the graph is left, parts of the
 * floor may still be unseen (a passage the local GVG closed off, clutter
 * that hid a door). A frontier is a free cell next to a never-observed one;
 * the robot drives to the nearest wide one along free cells, accesses the
 * GVG there and explores on from it. */
#pragma once

#include <gvgmap/gvg/openSpaces.h>
#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/math/TPoint2D.h>
#include <mrpt/math/TPose2D.h>

#include <optional>
#include <vector>

namespace gvgmap::gvg
{
struct TFrontierOptions : public mrpt::config::CLoadableOptions
{
	bool enabled = true;
	/** [m] frontier stretches shorter than this are not ways on (0.5, a
	 * 0.7 m door less the cells beside its frame): gaps between beams,
	 * corners the laser did not face. Cells next to an occupied one are no
	 * frontier (the holes of walls seen at grazing angles). */
	double min_length = 0.5;
	/** [m] path cells are at least this far from anything not seen free
	 * (0.3: the robot radius plus 5 cm, so 0.7-0.8 m doors pass); nearer
	 * than twice this, a cell costs more (paths keep to the middle) */
	double clearance = 0.3;
	/** [m] the goal is a path cell this near to the frontier (0.7) */
	double goal_distance = 0.7;
	double max_travel_time = 90;  //!< [s] a frontier not reached is given up
	/** [m] a given-up or visited frontier stops others this near (1.5) */
	double forget_radius = 1.5;

	void loadFromConfigFile(
	    const mrpt::config::CConfigFileBase& c,
	    const std::string& section) override;
	void saveToConfigFile(
	    mrpt::config::CConfigFileBase& c,
	    const std::string& section) const override;
};

struct TFrontierPath
{
	std::vector<mrpt::math::TPoint2D> path;  //!< robot cell to goal, 0.2 m
	mrpt::math::TPoint2D frontier;  //!< the frontier cell nearest the goal
	double length = 0;              //!< [m]
};

/** Near the robot, path cells less clear than o.clearance are passable
 * too: the robot may stand nearer to a wall than the clearance (a dead end
 * in clutter) and must be able to leave. */
struct TLeaveRule
{
	double radius = 1.0;     //!< [m] around the robot
	double clearance = 0.5;  //!< times o.clearance; 0: any free cell
	/** Poses the robot drove through (grid frame): their cells are
	 * passable wherever they are (the way back out of a room whose door
	 * leaves the grid too little clearance). */
	const std::vector<mrpt::math::TPose2D>* driven = nullptr;
};

/** The nearest frontier by path length over cells at least o.clearance
 * from any cell not seen free (free: occupancy below freeProbability) in
 * seen.grid() (less near the robot: `leave`); cells within
 * one cell of a wall return are not frontiers, among frontier stretches at
 * least o.min_length long and farther than o.forget_radius from every
 * point of `forget`. nullopt if none is reachable from `robot`. */
std::optional<TFrontierPath> nearestFrontier(
    const COpenSpaceMapper& seen, const mrpt::math::TPoint2D& robot,
    const TFrontierOptions& o, double freeProbability,
    const std::vector<mrpt::math::TPoint2D>& forget,
    const TLeaveRule& leave = {});

/** The path over the same cells to one within 0.3 m of `target`
 * (frontier = target); nullopt if there is none. */
std::optional<TFrontierPath> pathTo(
    const COpenSpaceMapper& seen, const mrpt::math::TPoint2D& robot,
    const mrpt::math::TPoint2D& target, const TFrontierOptions& o,
    double freeProbability, const TLeaveRule& leave = {});

/** Whether p is still a frontier: a free cell within `radius` of it has a
 * never-observed neighbour. */
bool isFrontierNear(
    const COpenSpaceMapper& seen, const mrpt::math::TPoint2D& p, double radius,
    double freeProbability);

}  // namespace gvgmap::gvg
