/* gvgmap: the heading drift of wheel odometry removed with the walls.
 * The heading is what drifts (wheel slip, turns in place) and what the
 * position errors grow from; the direction of a wall fitted over metres of
 * returns is known to a few hundredths of a degree, where point-to-point
 * ICP (MRPT's CICP, measured on the simulator) was off by ~0.5 deg per
 * match and made turns in place worse than the odometry.
 * The long segments of the scan are paired with a small map of walls (odometry
 * frame, corrected) every check_distance or check_deg of motion; the
 * weighted mean direction difference of the pairs corrects the heading
 * (a Kalman update against the odometry's drift since the last check). Walls
 * that pair with none join the map, walls the robot moved away from leave it:
 * the error adds up only where new walls come into view, not while the robot
 * turns on the spot or drives along known walls. The translation is kept from
 * the odometry: a corridor tells nothing along its walls. */
#pragma once

#include <gvgmap/laser/scanFilter.h>
#include <gvgmap/laser/segmentation.h>
#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/math/TPose2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose2D.h>

#include <cmath>
#include <optional>
#include <vector>

namespace gvgmap::laser
{
struct TWallHeadingOptions : public mrpt::config::CLoadableOptions
{
	bool enabled = true;              //!< false: the odometry as it is
	double check_distance = 0.3;      //!< [m] heading checked this often ...
	double check_deg = 10;            //!< [deg] ... or after this rotation
	double min_wall_length = 1.0;     //!< [m] segments used as walls
	double max_angle_deg = 3;         //!< [deg] wall pairing: direction ...
	double max_offset = 0.25;         //!< [m] ... and distance between lines
	double min_matched_length = 2.0;  //!< [m] of paired walls for a fix
	double map_radius = 10;           //!< [m] walls farther are forgotten
	/** [deg] a check's correction larger than this is rejected: more than
	 * the odometry drifts over check_distance / check_deg (a false pair) */
	double max_correction_deg = 1.0;
	/** [deg] error of a wall direction beyond what its fit says (ragged
	 * walls, imperfect pairs): the floor of the measurement noise */
	double wall_sigma_deg = 0.1;
	/** [deg] Manhattan world: walls within this of the building's axes
	 * (the mode of the wall directions modulo 90 deg, see TAxisVotes) give the
	 * heading directly, with no error adding up; 0 turns it off (buildings
	 * whose walls are not at right angles) */
	double manhattan_tolerance_deg = 3.0;
	/** [m] of walls seen before the building's axis is chosen (the mode of
	 * their directions modulo 90 deg): one scan of a room with angled
	 * cupboards can put it 9 deg off */
	double manhattan_axis_length = 15;
	/** share of those walls within 1 deg of the mode for it to be the axis
	 * (less: no axis yet, the walls are only paired with each other) */
	double manhattan_axis_share = 0.3;
	/** Odometry heading noise (1 sigma, the simulator's defaults): per
	 * rotation [rad/rad] and per metre driven [deg/m] */
	double odometry_rotation_noise = 0.03;
	double odometry_heading_noise_deg = 0.57;

	void loadFromConfigFile(
	    const mrpt::config::CConfigFileBase& c,
	    const std::string& section) override;
	void saveToConfigFile(
	    mrpt::config::CConfigFileBase& c,
	    const std::string& section) const override;
};

/** Pairs `walls` (robot frame, placed by `pose`) with `mapWalls`: per wall
 * the index of its map wall (same direction modulo pi within
 * max_angle_deg, the midpoint within max_offset of the map wall's line and
 * along its extent), or -1. `heading` receives the correction of pose.phi
 * that best aligns the pairs (mean weighted by the inverse variances of
 * the walls' directions), nullopt when less than min_matched_length of
 * walls pair or when it exceeds max_correction_deg; `variance` its
 * variance from the fits [rad^2]. */
std::vector<int> pairWalls(
    const std::vector<TLineSegment>& mapWalls,
    const std::vector<TLineSegment>& walls, const mrpt::poses::CPose2D& pose,
    const TWallHeadingOptions& o, std::optional<double>& heading,
    double* variance = nullptr);

/** The heading correction of pose.phi that puts `walls` (robot frame)
 * within manhattan_tolerance_deg of the axis `axis` (modulo 90 deg) exactly
 * on it, with its variance [rad^2]; nullopt when less than
 * min_matched_length of walls are near the axes. */
std::optional<std::pair<double, double>> axisHeading(
    const std::vector<TLineSegment>& walls, const mrpt::poses::CPose2D& pose,
    double axis, const TWallHeadingOptions& o);

/** Votes of wall directions modulo 90 deg (a 0.5 deg histogram): the
 * building's axis is their mode, refined by the inverse-variance weighted
 * mean of the directions within 1 deg of it. */
struct TAxisVotes
{
	/** Adds the walls (robot frame) of a robot heading `phi` [rad]. */
	void add(const std::vector<TLineSegment>& walls, double phi);
	/** The axis [rad, in (-pi/4, pi/4]] once `minLength` metres of walls
	 * voted and `minShare` of them lie within 1 deg of the mode. */
	std::optional<double> axis(double minLength, double minShare) const;

	static constexpr int kBins = 180;
	double length[kBins] = {};    //!< [m] of walls per bin
	double weight[kBins] = {};    //!< sum of inverse variances
	double weighted[kBins] = {};  //!< ... times the offset from bin centre
	double total = 0;             //!< [m] of walls
};

class CWallHeading
{
public:
	explicit CWallHeading(
	    const TWallHeadingOptions& o = TWallHeadingOptions(),
	    const TScanFilterOptions& filter = TScanFilterOptions(),
	    const TSegmentationOptions& segmentation = TSegmentationOptions())
	    : m_opts(o), m_filter(filter), m_segmentation(segmentation)
	{
	}
	/** The corrected pose (odometry frame) of the robot at this scan,
	 * given the odometry's. */
	mrpt::math::TPose2D update(
	    const mrpt::obs::CObservation2DRangeScan& scan,
	    const mrpt::math::TPose2D& odometry);
	/** The heading's standard deviation [rad] when it is absolute (the
	 * Manhattan option has the building's axis: no error adds up), nullopt
	 * when it is only relative to the walls in view. */
	std::optional<double> absoluteHeadingSigma() const
	{
		if (!m_opts.enabled || m_opts.manhattan_tolerance_deg <= 0 || !m_axis)
			return std::nullopt;
		return std::sqrt(m_variance);
	}
	size_t accepted() const { return m_accepted; }
	size_t rejected() const { return m_rejected; }

private:
	TWallHeadingOptions m_opts;
	TScanFilterOptions m_filter;
	TSegmentationOptions m_segmentation;
	std::optional<mrpt::poses::CPose2D> m_lastOdometry, m_lastCheck;
	mrpt::poses::CPose2D m_pose;      //!< corrected pose
	double m_variance = 0;            //!< of its heading w.r.t. the map [rad^2]
	std::optional<double> m_axis;     //!< the building's axis (odometry frame)
	TAxisVotes m_axisVotes;           //!< until the axis is chosen
	std::vector<TLineSegment> m_map;  //!< walls, corrected odometry frame
	size_t m_accepted = 0, m_rejected = 0;
};

}  // namespace gvgmap::laser
