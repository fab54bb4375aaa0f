/* gvgmap: the simulated differential-drive base. True motion comes from
 * MRPT's CVehicleSimul_DiffDriven (first-order velocity response) with our
 * own acceleration and velocity limits; the odometry it reports is the true
 * motion corrupted, per reading, by the classic odometry error model
 * (Thrun et al., Probabilistic Robotics, 5.4: rot1/trans/rot2 noise
 * proportional to the rotation and translation of each increment). */
#pragma once

#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/kinematics/CVehicleSimul_DiffDriven.h>
#include <mrpt/math/TPose2D.h>

#include <random>

namespace gvgmap::sim
{
struct TRobotSimOptions : public mrpt::config::CLoadableOptions
{
	double max_v = 0.6;          //!< [m/s]
	double max_w = 1.2;          //!< [rad/s]
	double max_acc_v = 0.8;      //!< [m/s^2]
	double max_acc_w = 2.0;      //!< [rad/s^2]
	double velocity_tau = 0.05;  //!< [s] first-order motor response
	double radius = 0.25;        //!< [m] footprint (collision checks)
	bool odometry_noise = true;
	double odo_alpha1 = 0.03;   //!< rotation std per rotation [rad/rad]
	double odo_alpha2 = 0.01;   //!< rotation std per distance [rad/m]
	double odo_alpha3 = 0.02;   //!< distance std per distance [m/m]
	double odo_alpha4 = 0.005;  //!< distance std per rotation [m/rad]

	void loadFromConfigFile(
	    const mrpt::config::CConfigFileBase& c,
	    const std::string& section) override;
	void saveToConfigFile(
	    mrpt::config::CConfigFileBase& c,
	    const std::string& section) const override;
};

class CSimRobot
{
public:
	CSimRobot(const TRobotSimOptions& o, const mrpt::math::TPose2D& start);

	/** Desired velocities; clamped to the limits. */
	void setVelocity(double v, double w);
	/** Advances the simulation by dt seconds. */
	void step(double dt);

	mrpt::math::TPose2D truePose() const;
	double trueV() const { return m_v; }
	double trueW() const { return m_w; }
	double time() const { return m_time; }
	double distance() const { return m_distance; }
	/** Odometry reading now: the previous reading composed with the noisy
	 * true increment since then. It starts at the true start pose (so the
	 * odometry frame is the world frame at t=0). */
	mrpt::math::TPose2D readOdometry(std::mt19937& rng);

private:
	TRobotSimOptions m_opts;
	mrpt::kinematics::CVehicleSimul_DiffDriven m_base;
	double m_cmdV = 0, m_cmdW = 0;  //!< after acceleration limits
	double m_wantV = 0, m_wantW = 0;
	double m_v = 0, m_w = 0, m_time = 0, m_distance = 0;
	mrpt::math::TPose2D m_lastTrue, m_odometry;
};

}  // namespace gvgmap::sim
