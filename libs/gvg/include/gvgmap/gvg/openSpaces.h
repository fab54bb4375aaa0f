/* gvgmap: the extent of open spaces (halls, rooms), which the paper leaves
 * as areas where the GVG is not reliable. The laser's free space is kept in
 * an occupancy grid (MRPT's COccupancyGridMap2D, in the odometry frame); at
 * the end, an open space is the union of the discs of radius
 * open_space_clearance that fit in the seen free space (a morphological
 * opening), the connected part holding open_space meet-points. Corridors
 * narrower than twice that radius are cut off at their mouths; the corners
 * of a room are rounded by it (a loss of 0.21 r^2 each). */
#pragma once

#include <gvgmap/gvg/TGvgGraph.h>
#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/math/TPose2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>

#include <cstdint>
#include <optional>
#include <unordered_set>

namespace gvgmap::gvg
{
struct TOpenSpaceOptions : public mrpt::config::CLoadableOptions
{
	double cell_size = 0.1;  //!< [m] grid of the seen free space
	/** A scan is inserted after this much motion since the last one
	 * (0.3 m, 15 deg): the free space changes little in between. */
	double insert_distance = 0.3;
	double insert_rotation_deg = 15;
	double max_range = 10.0;  //!< [m] beams are used up to this range
	/** Cells with an occupancy probability below this are free (0.4). */
	double free_probability = 0.4;
	double simplify = 0.1;  //!< [m] outline tolerance (Douglas-Peucker)

	void loadFromConfigFile(
	    const mrpt::config::CConfigFileBase& c,
	    const std::string& section) override;
	void saveToConfigFile(
	    mrpt::config::CConfigFileBase& c,
	    const std::string& section) const override;
};

class COpenSpaceMapper
{
public:
	explicit COpenSpaceMapper(const TOpenSpaceOptions& o = TOpenSpaceOptions());

	/** Inserts `scan` seen from `robot` (odometry frame) when the robot has
	 * moved insert_distance or turned insert_rotation_deg since the last
	 * inserted scan (the first one always). True if inserted. */
	bool insertScan(
	    const mrpt::obs::CObservation2DRangeScan& scan,
	    const mrpt::math::TPose2D& robot);

	/** Replaces g.openSpaces and every node's openSpace: each open_space
	 * node joins the region of opened free cells at its position, or the
	 * nearest within discRadius; nodes in one region share it. A node
	 * with no region near keeps openSpace = -1. */
	void recordOpenSpaces(TGvgGraph& g, double discRadius) const;

	const mrpt::maps::COccupancyGridMap2D& grid() const { return m_grid; }
	size_t insertedScans() const { return m_inserted; }
	/** Cells holding a laser return: grows while new walls are seen. */
	size_t wallCells() const { return m_walls.size(); }
	/** Whether a laser return of an inserted scan fell in the grid cell of
	 * (x, y). The grid's own occupied cells miss parts of walls: rays seen
	 * at grazing angles clear them again (frontiers need the walls). */
	bool isWall(double x, double y) const;
	/** Whether every cell from distance d0 to d1 along the ray from p at
	 * `bearing` was seen free (the way is known to be open). */
	bool seenFreeRay(
	    const mrpt::math::TPoint2D& p, double bearing, double d0,
	    double d1) const;
	/** seenFreeRay() for every ray parallel to it within halfWidth (one per
	 * cell): a way that wide is known to be open. */
	bool seenFreeBand(
	    const mrpt::math::TPoint2D& p, double bearing, double d0, double d1,
	    double halfWidth) const;
	/** Whether no way beyond a dead end at `at` (exit at exitBearing) was
	 * seen open: rays over +-80 deg about the way on, from half its
	 * clearance to 1.5 x its clearance + 0.3 m. A way seen open there (a
	 * door passed through, a corridor going on, a GVG fragment of a partial
	 * view) is no dead end. */
	bool enclosedDeadEnd(
	    const mrpt::math::TPoint2D& at, double clearance,
	    double exitBearing) const;
	/** Whether walls seen so far close the way from a junction at `at`
	 * along `bearing`: every ray within +-halfFan of it (every 5 deg)
	 * meets an occupied cell (isOccupied()) before `reach`. Unknown cells
	 * do not close it: a way into unseen space is open. */
	bool closedWay(
	    const mrpt::math::TPoint2D& at, double bearing, double halfFan,
	    double reach) const;
	/** Whether the cell of (x, y) is occupied by the grid's evidence
	 * (occupancy probability above 1 - free_probability): unlike isWall(),
	 * a return of something that later moved away does not count. */
	bool isOccupied(double x, double y) const;
	/** Whether the cell of (x, y) was seen free and holds no return. */
	bool isFree(double x, double y) const;
	/** Marks the cell of (x, y) as holding a return (an obstacle seen by
	 * other means, e.g. one that stopped the robot). */
	void addWall(double x, double y) { m_walls.insert(wallKey(x, y)); }

private:
	uint64_t wallKey(double x, double y) const;
	/** The grid's value (free probability) of the cell of (x, y); none
	 * outside the grid. */
	std::optional<float> cellValue(double x, double y) const;
	std::unordered_set<uint64_t> m_walls;
	TOpenSpaceOptions m_opts;
	mrpt::maps::COccupancyGridMap2D m_grid;
	std::optional<mrpt::math::TPose2D> m_lastInsert;
	size_t m_inserted = 0;
};

}  // namespace gvgmap::gvg
