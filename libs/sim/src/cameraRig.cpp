#include <gvgmap/sim/cameraRig.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/exceptions.h>

#include <cmath>

namespace gvgmap::sim
{
using mrpt::DEG2RAD;
using mrpt::poses::CPose3D;

mrpt::img::TCamera TCameraRigOptions::intrinsics() const
{
	mrpt::img::TCamera c;
	c.ncols = ncols;
	c.nrows = nrows;
	c.fx(fx);
	c.fy(fy);
	c.cx(cx);
	c.cy(cy);
	c.k1(k1);
	c.k2(k2);
	c.p1(p1);
	c.p2(p2);
	c.k3(k3);
	return c;
}

CPose3D TCameraRigOptions::nominalTsc() const
{
	return CPose3D(
	    T_sc_x, T_sc_y, T_sc_z, DEG2RAD(T_sc_alpha_deg), DEG2RAD(T_sc_beta_deg),
	    DEG2RAD(T_sc_gamma_deg));
}

CPose3D TCameraRigOptions::trueTsc() const
{
	return nominalTsc() +
	       CPose3D(
	           T_sc_err_x, T_sc_err_y, T_sc_err_z, DEG2RAD(T_sc_err_alpha_deg),
	           DEG2RAD(T_sc_err_beta_deg), DEG2RAD(T_sc_err_gamma_deg));
}

double TCameraRigOptions::panAt(double t) const
{
	if (pan_mode == "fixed")
		return DEG2RAD(pan_deg);
	return DEG2RAD(pan_amplitude_deg) * std::sin(2 * M_PI * t / pan_period_s);
}

double TCameraRigOptions::tilt() const
{
	return DEG2RAD(tilt_deg);
}

CPose3D cameraPoseOnRobot(
    const CPose3D& laserOnRobot, const CPose3D& Tsc, double pan, double tilt)
{
	// MRPT pitch > 0 is nose down: looking up is a negative pitch.
	const CPose3D panTilt(0, 0, 0, pan, -tilt, 0);
	const CPose3D optical(0, 0, 0, DEG2RAD(-90.0), 0, DEG2RAD(-90.0));
	return laserOnRobot + Tsc + panTilt + optical;
}

void TCameraRigOptions::loadFromConfigFile(
    const mrpt::config::CConfigFileBase& c, const std::string& s)
{
	sensor_label = c.read_string(s, "sensor_label", sensor_label);
	MRPT_LOAD_CONFIG_VAR(ncols, int, c, s);
	MRPT_LOAD_CONFIG_VAR(nrows, int, c, s);
	MRPT_LOAD_CONFIG_VAR(fx, double, c, s);
	MRPT_LOAD_CONFIG_VAR(fy, double, c, s);
	MRPT_LOAD_CONFIG_VAR(cx, double, c, s);
	MRPT_LOAD_CONFIG_VAR(cy, double, c, s);
	MRPT_LOAD_CONFIG_VAR(k1, double, c, s);
	MRPT_LOAD_CONFIG_VAR(k2, double, c, s);
	MRPT_LOAD_CONFIG_VAR(p1, double, c, s);
	MRPT_LOAD_CONFIG_VAR(p2, double, c, s);
	MRPT_LOAD_CONFIG_VAR(k3, double, c, s);
	MRPT_LOAD_CONFIG_VAR(rate_hz, double, c, s);
	MRPT_LOAD_CONFIG_VAR(T_sc_x, double, c, s);
	MRPT_LOAD_CONFIG_VAR(T_sc_y, double, c, s);
	MRPT_LOAD_CONFIG_VAR(T_sc_z, double, c, s);
	MRPT_LOAD_CONFIG_VAR(T_sc_alpha_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(T_sc_beta_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(T_sc_gamma_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(T_sc_err_x, double, c, s);
	MRPT_LOAD_CONFIG_VAR(T_sc_err_y, double, c, s);
	MRPT_LOAD_CONFIG_VAR(T_sc_err_z, double, c, s);
	MRPT_LOAD_CONFIG_VAR(T_sc_err_alpha_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(T_sc_err_beta_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(T_sc_err_gamma_deg, double, c, s);
	pan_mode = c.read_string(s, "pan_mode", pan_mode);
	MRPT_LOAD_CONFIG_VAR(pan_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(pan_amplitude_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(pan_period_s, double, c, s);
	MRPT_LOAD_CONFIG_VAR(tilt_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(noise_std, double, c, s);
	MRPT_LOAD_CONFIG_VAR(motion_blur, bool, c, s);
	MRPT_LOAD_CONFIG_VAR(exposure_s, double, c, s);
	image_format = c.read_string(s, "image_format", image_format);
	ASSERT_GE_(ncols, 16);
	ASSERT_GE_(nrows, 16);
	ASSERT_GT_(fx, 0.0);
	ASSERT_GT_(fy, 0.0);
	ASSERT_GT_(rate_hz, 0.0);
	ASSERT_GT_(pan_period_s, 0.0);
	ASSERTMSG_(
	    pan_mode == "sweep" || pan_mode == "fixed",
	    "pan_mode must be sweep or fixed");
	ASSERTMSG_(
	    image_format == "png" || image_format == "jpg",
	    "image_format must be png or jpg");
}

void TCameraRigOptions::saveToConfigFile(
    mrpt::config::CConfigFileBase& c, const std::string& s) const
{
	c.write(s, "sensor_label", sensor_label, 30, 50, "label of the images");
	MRPT_SAVE_CONFIG_VAR_COMMENT(ncols, "[px] image width");
	MRPT_SAVE_CONFIG_VAR_COMMENT(nrows, "[px] image height");
	MRPT_SAVE_CONFIG_VAR_COMMENT(fx, "[px] focal length (pinhole)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(fy, "[px]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(cx, "[px] principal point");
	MRPT_SAVE_CONFIG_VAR_COMMENT(cy, "[px]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(k1, "radial distortion (OpenCV model)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(k2, "");
	MRPT_SAVE_CONFIG_VAR_COMMENT(p1, "tangential distortion");
	MRPT_SAVE_CONFIG_VAR_COMMENT(p2, "");
	MRPT_SAVE_CONFIG_VAR_COMMENT(k3, "");
	MRPT_SAVE_CONFIG_VAR_COMMENT(rate_hz, "[Hz] images per second");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    T_sc_x, "[m] T_sc: platform in the laser frame");
	MRPT_SAVE_CONFIG_VAR_COMMENT(T_sc_y, "[m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(T_sc_z, "[m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(T_sc_alpha_deg, "[deg] yaw");
	MRPT_SAVE_CONFIG_VAR_COMMENT(T_sc_beta_deg, "[deg] pitch");
	MRPT_SAVE_CONFIG_VAR_COMMENT(T_sc_gamma_deg, "[deg] roll (close to 0)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(T_sc_err_x, "[m] true T_sc = T_sc (+) this");
	MRPT_SAVE_CONFIG_VAR_COMMENT(T_sc_err_y, "[m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(T_sc_err_z, "[m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(T_sc_err_alpha_deg, "[deg]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(T_sc_err_beta_deg, "[deg]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(T_sc_err_gamma_deg, "[deg]");
	c.write(s, "pan_mode", pan_mode, 30, 50, "sweep | fixed");
	MRPT_SAVE_CONFIG_VAR_COMMENT(pan_deg, "[deg] pan when fixed (> 0 left)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(pan_amplitude_deg, "[deg] sweep amplitude");
	MRPT_SAVE_CONFIG_VAR_COMMENT(pan_period_s, "[s] sweep period");
	MRPT_SAVE_CONFIG_VAR_COMMENT(tilt_deg, "[deg] tilt (> 0 looks up)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(noise_std, "[grey levels] pixel noise");
	MRPT_SAVE_CONFIG_VAR_COMMENT(motion_blur, "blur with the turn rate");
	MRPT_SAVE_CONFIG_VAR_COMMENT(exposure_s, "[s] exposure (motion blur)");
	c.write(s, "image_format", image_format, 30, 50, "png | jpg");
}

}  // namespace gvgmap::sim
