/* gvgmap: what the exploration loop needs from a robot, simulated or real:
 * scans with the odometry at their time in, velocity commands out. */
#pragma once

#include <mrpt/math/TPose2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>

namespace gvgmap::gvg
{
struct TRobotScan
{
	mrpt::obs::CObservation2DRangeScan::Ptr scan;
	mrpt::math::TPose2D odometry;  //!< robot pose by odometry at scan time
	double time = 0;               //!< [s]
};

class IRobot
{
public:
	virtual ~IRobot() = default;
	/** Sends the velocity command applied until the next call [m/s, rad/s]. */
	virtual void setVelocity(double v, double w) = 0;
	/** Blocks until the next scan; false when the robot stops (time limit,
	 * shutdown). */
	virtual bool nextScan(TRobotScan& out) = 0;
};

}  // namespace gvgmap::gvg
