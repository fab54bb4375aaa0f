/* gvgmap: pure-pursuit path follower for the simulated robot (gvgmap-sim
 * drives along user waypoints with it). Turns in place when the target is
 * far off the heading, slows down before the last waypoint. */
#pragma once

#include <mrpt/math/TPoint2D.h>
#include <mrpt/math/TPose2D.h>

#include <vector>

namespace gvgmap::sim
{
struct TPurePursuitOptions
{
	double lookahead = 0.8;         //!< [m]
	double max_v = 0.5;             //!< [m/s]
	double max_w = 1.0;             //!< [rad/s]
	double goal_tolerance = 0.15;   //!< [m]
	double turn_in_place_deg = 60;  //!< larger heading errors: rotate only
};

class CPurePursuit
{
public:
	CPurePursuit(
	    std::vector<mrpt::math::TPoint2D> path, const TPurePursuitOptions& o);

	/** Velocity command for the current pose; (0, 0) once arrived. */
	void command(const mrpt::math::TPose2D& pose, double& v, double& w);
	bool arrived() const { return m_arrived; }
	/** Heading from the first waypoint to the second (start pose). */
	double initialHeading() const;
	double pathLength() const { return m_cum.back(); }

private:
	mrpt::math::TPoint2D pointAt(double s) const;
	std::vector<mrpt::math::TPoint2D> m_path;
	std::vector<double> m_cum;  //!< arc length at each waypoint
	TPurePursuitOptions m_opts;
	double m_progress = 0;  //!< arc length of the last projection
	bool m_arrived = false;
};

/** Parses "x,y;x,y;..." (waypoints on the command line). Throws
 * std::invalid_argument naming the bad item. */
std::vector<mrpt::math::TPoint2D> parseWaypoints(const std::string& text);
/** Reads a path file: one "x y" or "x,y" per line (extra columns such as
 * yaw are ignored, # comments). Throws std::runtime_error "FILE:LINE: ...". */
std::vector<mrpt::math::TPoint2D> loadPathFile(const std::string& file);

}  // namespace gvgmap::sim
