/* gvgmap: simulated 2D laser range finder. Exact ray casting against the
 * world's wall segments: each segment is transformed into the sensor frame
 * and "rasterised" over the beams it spans (one atan2 per end point, one
 * ray-line intersection per covered beam), so a scan costs O(segments +
 * covered beams). Defaults: SICK LMS200 (180 deg, 361 beams, 80 m, 1 cm
 * noise); Hokuyo-like scanners are a matter of options. */
#pragma once

#include <gvgmap/sim/TWorld.h>
#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/math/TPose2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose3D.h>

#include <random>
#include <vector>

namespace gvgmap::sim
{
struct TLaserSimOptions : public mrpt::config::CLoadableOptions
{
	std::string sensor_label = "LASER";
	double aperture_deg = 180;  //!< field of view
	int beams = 361;
	double max_range = 80;      //!< [m] beyond: no return (invalid range)
	double range_std = 0.01;    //!< [m] Gaussian range noise
	bool right_to_left = true;  //!< beam 0 is the rightmost one (MRPT default)
	/** Pose of the laser on the robot (x, y, z [m], yaw, pitch, roll [deg]);
	 * only x, y, z and yaw are simulated (the scan plane is horizontal). */
	double pose_x = 0.2, pose_y = 0, pose_z = 0.3, pose_yaw_deg = 0;
	double rate_hz = 10;
	double dropout_prob = 0;  //!< a beam returns nothing
	/** Probability that a beam on a depth discontinuity returns a range
	 * between the two surfaces (mixed pixel), as real LMS200 do. */
	double mixed_pixel_prob = 0;

	mrpt::poses::CPose3D sensorPose() const;
	void loadFromConfigFile(
	    const mrpt::config::CConfigFileBase& c,
	    const std::string& section) override;
	void saveToConfigFile(
	    mrpt::config::CConfigFileBase& c,
	    const std::string& section) const override;
};

class CLaserSimulator
{
public:
	CLaserSimulator(const TWorld& world, const TLaserSimOptions& opts);

	/** Noise-free ranges from a sensor pose in the world (2D); beams with no
	 * surface within max_range get +inf. Beam order follows right_to_left. */
	void castRanges(
	    const mrpt::math::TPose2D& sensorPose,
	    std::vector<double>& ranges) const;

	/** A full observation as a real driver would give it, robot at
	 * robotPose (world frame), noise drawn from rng. */
	void simulate(
	    const mrpt::math::TPose2D& robotPose,
	    mrpt::obs::CObservation2DRangeScan& out, std::mt19937& rng) const;

	const TLaserSimOptions& options() const { return m_opts; }

private:
	struct TSeg
	{
		double ax, ay, bx, by;
	};
	std::vector<TSeg> m_segs;
	TLaserSimOptions m_opts;
	double m_firstAngle = 0, m_step = 0;  //!< beam angles, sensor frame
	std::vector<double> m_cos, m_sin;     //!< beam directions, sensor frame
};

}  // namespace gvgmap::sim
