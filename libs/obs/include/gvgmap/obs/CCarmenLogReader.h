/* gvgmap: streaming reader of CARMEN text logs (plain .log or gzipped
 * .log.gz), as distributed by the Radish repository.
 *
 * Lines understood (fields separated by blanks):
 *  - ODOM x y theta tv rv accel timestamp [host logger_timestamp]
 *      -> mrpt::obs::CObservationOdometry, sensorLabel "ODOM"
 *  - FLASER|RLASER n r_1..r_n x y theta odom_x odom_y odom_theta timestamp
 *    [host logger_timestamp]
 *      -> mrpt::obs::CObservation2DRangeScan with n beams over 180 deg, the
 *      first at -90 deg (rightToLeft), sensorLabel "FLASER"/"RLASER", laser
 *      at the robot origin; x y theta becomes the item's truth and
 *      odom_x odom_y odom_theta its odometry.
 *  - ROBOTLASER1 type start_angle fov resolution max_range accuracy
 *    remission_mode n r_1..r_n m e_1..e_m laser_x laser_y laser_theta
 *    robot_x robot_y robot_theta tv rv fwd_safety side_safety turn_axis
 *    timestamp [host logger_timestamp]
 *      -> CObservation2DRangeScan, sensorLabel "ROBOTLASER1", the laser pose
 *      on the robot from laser pose (-) robot pose, truth = robot pose.
 * Empty lines, '#' comments, PARAM and other message types are skipped.
 * Timestamps are relative seconds, converted with mrpt::Clock::fromDouble().
 * A timestamp older than the previous one of the same stream (sensor label:
 * ODOM, FLASER...) gives a warning; the item is returned all the same.
 */
#pragma once

#include <gvgmap/obs/CInputReader.h>

#include <cstddef>
#include <memory>
#include <string>

namespace gvgmap::obs
{
class CCarmenLogReader : public CInputReader
{
public:
	struct TOptions
	{
		/** FLASER/RLASER max range [m], default 81.9: ranges >= maxRange
		 * (and <= 0) are flagged invalid. ROBOTLASER1 lines carry theirs. */
		double maxRange = 81.9;
		/** Return the ODOM lines as CObservationOdometry items. */
		bool readOdometry = true;
		/** Return the laser lines as CObservation2DRangeScan items. */
		bool readScans = true;
	};

	/** Opens the file; throws std::runtime_error("FILE: cannot open ...")
	 * when it is missing or unreadable. */
	explicit CCarmenLogReader(const std::string& path);
	CCarmenLogReader(const std::string& path, const TOptions& options);
	~CCarmenLogReader() override;

	bool next(TInputItem& out) override;
	std::string formatName() const override { return "carmen"; }
	double progress() const override;

	const TOptions& options() const { return m_options; }
	/** Laser items returned so far. */
	size_t scansRead() const { return m_scans; }
	/** Odometry items returned so far. */
	size_t odometryRead() const { return m_odometry; }
	/** Lines read so far (all kinds). */
	size_t linesRead() const;
	/** Lines of other message types skipped (PARAM, NEFF, SYNC...). */
	size_t linesSkipped() const { return m_skipped; }

private:
	struct Impl;
	std::unique_ptr<Impl> m_impl;
	TOptions m_options;
	size_t m_scans = 0, m_odometry = 0, m_skipped = 0;
};

}  // namespace gvgmap::obs
