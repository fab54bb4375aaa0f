#include <gvgmap/sim/CSimRobot.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/exceptions.h>
#include <mrpt/math/wrap2pi.h>

#include <algorithm>
#include <cmath>

namespace gvgmap::sim
{
void TRobotSimOptions::loadFromConfigFile(
    const mrpt::config::CConfigFileBase& c, const std::string& s)
{
	MRPT_LOAD_CONFIG_VAR(max_v, double, c, s);
	MRPT_LOAD_CONFIG_VAR(max_w, double, c, s);
	MRPT_LOAD_CONFIG_VAR(max_acc_v, double, c, s);
	MRPT_LOAD_CONFIG_VAR(max_acc_w, double, c, s);
	MRPT_LOAD_CONFIG_VAR(velocity_tau, double, c, s);
	MRPT_LOAD_CONFIG_VAR(radius, double, c, s);
	MRPT_LOAD_CONFIG_VAR(odometry_noise, bool, c, s);
	MRPT_LOAD_CONFIG_VAR(odo_alpha1, double, c, s);
	MRPT_LOAD_CONFIG_VAR(odo_alpha2, double, c, s);
	MRPT_LOAD_CONFIG_VAR(odo_alpha3, double, c, s);
	MRPT_LOAD_CONFIG_VAR(odo_alpha4, double, c, s);
	ASSERT_GT_(max_v, 0.0);
	ASSERT_GT_(max_w, 0.0);
	ASSERT_GT_(max_acc_v, 0.0);
	ASSERT_GT_(max_acc_w, 0.0);
	ASSERT_GE_(velocity_tau, 0.0);
}

void TRobotSimOptions::saveToConfigFile(
    mrpt::config::CConfigFileBase& c, const std::string& s) const
{
	MRPT_SAVE_CONFIG_VAR_COMMENT(max_v, "[m/s] top speed");
	MRPT_SAVE_CONFIG_VAR_COMMENT(max_w, "[rad/s] top turn rate");
	MRPT_SAVE_CONFIG_VAR_COMMENT(max_acc_v, "[m/s^2]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(max_acc_w, "[rad/s^2]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    velocity_tau, "[s] first-order motor response time");
	MRPT_SAVE_CONFIG_VAR_COMMENT(radius, "[m] robot footprint radius");
	MRPT_SAVE_CONFIG_VAR_COMMENT(odometry_noise, "corrupt the odometry");
	MRPT_SAVE_CONFIG_VAR_COMMENT(odo_alpha1, "[rad/rad] rotation noise");
	MRPT_SAVE_CONFIG_VAR_COMMENT(odo_alpha2, "[rad/m] rotation noise");
	MRPT_SAVE_CONFIG_VAR_COMMENT(odo_alpha3, "[m/m] distance noise");
	MRPT_SAVE_CONFIG_VAR_COMMENT(odo_alpha4, "[m/rad] distance noise");
}

CSimRobot::CSimRobot(
    const TRobotSimOptions& o, const mrpt::math::TPose2D& start)
    : m_opts(o), m_lastTrue(start), m_odometry(start)
{
	m_base.setCurrentGTPose(start);
	m_base.setCurrentOdometricPose(start);
	m_base.setDelayModelParams(o.velocity_tau, 0.0);
}

void CSimRobot::setVelocity(double v, double w)
{
	m_wantV = std::clamp(v, -m_opts.max_v, m_opts.max_v);
	m_wantW = std::clamp(w, -m_opts.max_w, m_opts.max_w);
}

void CSimRobot::step(double dt)
{
	const double dv = m_opts.max_acc_v * dt, dw = m_opts.max_acc_w * dt;
	m_cmdV += std::clamp(m_wantV - m_cmdV, -dv, dv);
	m_cmdW += std::clamp(m_wantW - m_cmdW, -dw, dw);
	m_base.movementCommand(m_cmdV, m_cmdW);
	const auto before = m_base.getCurrentGTPose();
	m_base.simulateOneTimeStep(dt);
	const auto after = m_base.getCurrentGTPose();
	m_distance += std::hypot(after.x - before.x, after.y - before.y);
	const auto vel = m_base.getCurrentGTVelLocal();
	m_v = vel.vx;
	m_w = vel.omega;
	m_time += dt;
}

mrpt::math::TPose2D CSimRobot::truePose() const
{
	return m_base.getCurrentGTPose();
}

mrpt::math::TPose2D CSimRobot::readOdometry(std::mt19937& rng)
{
	const auto now = truePose();
	const auto inc = now - m_lastTrue;  // in the previous robot frame
	m_lastTrue = now;
	mrpt::math::TPose2D noisy = inc;
	const double trans = std::hypot(inc.x, inc.y);
	if (m_opts.odometry_noise && (trans > 1e-9 || std::abs(inc.phi) > 1e-9))
	{
		// rot1 / trans / rot2 decomposition of the increment.
		const double rot1 = trans > 1e-6 ? std::atan2(inc.y, inc.x) : 0.0;
		const double rot2 = mrpt::math::wrapToPi(inc.phi - rot1);
		std::normal_distribution<double> n01(0, 1);
		const auto& o = m_opts;
		const double r1 = rot1 + n01(rng) * (o.odo_alpha1 * std::abs(rot1) +
		                                     o.odo_alpha2 * trans);
		const double t =
		    trans +
		    n01(rng) * (o.odo_alpha3 * trans +
		                o.odo_alpha4 * (std::abs(rot1) + std::abs(rot2)));
		const double r2 = rot2 + n01(rng) * (o.odo_alpha1 * std::abs(rot2) +
		                                     o.odo_alpha2 * trans);
		noisy = {
		    t * std::cos(r1), t * std::sin(r1), mrpt::math::wrapToPi(r1 + r2)};
	}
	m_odometry = m_odometry + noisy;
	return m_odometry;
}

}  // namespace gvgmap::sim
