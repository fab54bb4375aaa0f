/* gvgmap: the pan-tilt camera of the simulated robot (paper, section 3).
 * Chain of frames, all MRPT poses (x forward, y left, z up):
 *   robot -> laser (the laser's sensorPose)
 *         -> pan-tilt platform at rest (T_sc: alpha = yaw, beta = pitch,
 *            gamma = roll, tx, ty, tz; section 3.2's six parameters)
 *         -> pan (yaw, > 0 to the left) then tilt (> 0 looks up)
 *         -> optical frame (z along the optical axis, x right, y down),
 * so CObservationImage::cameraPose (the optical frame on the robot) carries
 * the pan-tilt state of every image. The images are rendered with the
 * true T_sc = nominal T_sc (+) T_sc error; the rawlog records the nominal
 * one, as a real robot records its configured (uncalibrated) transform. */
#pragma once

#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/img/TCamera.h>
#include <mrpt/poses/CPose3D.h>

#include <string>

namespace gvgmap::sim
{
struct TCameraRigOptions : public mrpt::config::CLoadableOptions
{
	std::string sensor_label = "CAMERA";
	int ncols = 640, nrows = 480;
	double fx = 500, fy = 500, cx = 319.5, cy = 239.5;
	double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;  //!< OpenCV distortion
	double rate_hz = 5;
	/** T_sc: the platform (at pan = tilt = 0) in the laser frame. */
	double T_sc_x = 0.05, T_sc_y = 0, T_sc_z = 0.9;
	double T_sc_alpha_deg = 0, T_sc_beta_deg = 0, T_sc_gamma_deg = 0;
	/** The truth differs from the nominal T_sc by this (calibration). */
	double T_sc_err_x = 0, T_sc_err_y = 0, T_sc_err_z = 0;
	double T_sc_err_alpha_deg = 0, T_sc_err_beta_deg = 0,
	       T_sc_err_gamma_deg = 0;
	/** Pan: "sweep" (pan_amplitude_deg * sin(2 pi t / pan_period_s)) or
	 * "fixed" (pan_deg). Tilt is fixed. */
	std::string pan_mode = "sweep";
	double pan_deg = 0, pan_amplitude_deg = 60, pan_period_s = 12;
	double tilt_deg = 10;
	double noise_std = 2.0;  //!< [grey levels] Gaussian pixel noise
	/** Horizontal motion blur of (turn rate x exposure x fx) pixels. */
	bool motion_blur = false;
	double exposure_s = 0.02;
	std::string image_format = "png";  //!< png (lossless) or jpg

	mrpt::img::TCamera intrinsics() const;
	mrpt::poses::CPose3D nominalTsc() const;
	mrpt::poses::CPose3D trueTsc() const;
	double panAt(double t) const;  //!< [rad]
	double tilt() const;           //!< [rad]

	void loadFromConfigFile(
	    const mrpt::config::CConfigFileBase& c,
	    const std::string& section) override;
	void saveToConfigFile(
	    mrpt::config::CConfigFileBase& c,
	    const std::string& section) const override;
};

/** The optical frame on the robot for a laser pose, T_sc, pan and tilt. */
mrpt::poses::CPose3D cameraPoseOnRobot(
    const mrpt::poses::CPose3D& laserOnRobot, const mrpt::poses::CPose3D& Tsc,
    double pan, double tilt);

}  // namespace gvgmap::sim
