/* gvgmap: the robot's pose corrected by matching each keyframe scan against
 * a map of the returns seen so far (scan-to-map, point-to-line).
 * CWallHeading removes the heading drift; the translation still drifts
 * (metres over a building floor), which duplicates meet-points and smears
 * the seen-space grid. Scan-to-scan ICP is not the answer in a corridor: it
 * sees no motion along the walls and loses the robot's progress. Here the
 * odometry is the prior of a Gauss-Newton estimate and the scan adds only
 * what its returns constrain (point-to-line residuals, the line being the
 * wall through the map point): along a featureless corridor the pose stays
 * where the odometry puts it, across it and at doors and corners the walls
 * pull it back onto the map. The map keeps one return per cell, each with
 * the normal of the wall it lies on (the least-squares line of its segment
 * in the scan that added it; returns on no segment are not kept); it is
 * searched with a nanoflann kd-tree rebuilt when it grows.
 * A match that moves the pose more than the prior allows is rejected (a
 * wrong pairing, a place seen again after a large drift). */
#pragma once

#include <gvgmap/laser/scanFilter.h>
#include <gvgmap/laser/segmentation.h>
#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/math/TPoint2D.h>
#include <mrpt/math/TPose2D.h>

#include <memory>
#include <vector>

namespace gvgmap::laser
{
struct TScanMatcherOptions : public mrpt::config::CLoadableOptions
{
	/** Off by default: on the simulator it cut Intel runs' drift from
	 * ~1.5 m to ~0.5 m but moved junction precision/recall by no more
	 * than the seed does (README, Results) */
	bool enabled = false;
	/** Also correct the heading (false: keep CWallHeading's, the prior) */
	bool correct_heading = false;
	double keyframe_distance = 0.2;  //!< [m] match and insert this often ...
	double keyframe_deg = 5;         //!< [deg] ... or after this rotation
	double cell = 0.05;              //!< [m] one map return per cell
	double max_range = 10;           //!< [m] returns farther are not used
	double max_pair_distance = 0.3;  //!< [m] scan point to map point
	double point_sigma = 0.03;       //!< [m] point-to-line residual noise
	uint32_t iterations = 8;         //!< Gauss-Newton iterations
	uint32_t min_pairs = 20;         //!< fewer: no correction
	/** Prior: the odometry between keyframes, 1 sigma, per metre driven
	 * [m/m] and [deg/m], with a floor [m] and [deg] */
	double odometry_sigma_per_m = 0.05;
	double odometry_sigma_floor = 0.01;
	double odometry_heading_sigma_deg_per_m = 1.0;
	double odometry_heading_sigma_floor_deg = 0.2;
	/** A correction larger than this many prior sigmas is rejected */
	double max_correction_sigmas = 5;

	void loadFromConfigFile(
	    const mrpt::config::CConfigFileBase& c,
	    const std::string& section) override;
	void saveToConfigFile(
	    mrpt::config::CConfigFileBase& c,
	    const std::string& section) const override;
};

class CScanMatcher
{
public:
	explicit CScanMatcher(const TScanMatcherOptions& o);
	~CScanMatcher();

	/** Is a keyframe due at this predicted pose (map frame)? */
	bool due(const mrpt::math::TPose2D& predicted) const;
	/** The pose of the robot at a keyframe (map frame): the scan (points
	 * in the robot frame, and its segments, whose lines give the map
	 * normals) matched against the map from the pose the odometry
	 * predicts, then inserted at the corrected pose. */
	mrpt::math::TPose2D update(
	    const TFilteredScan& scan, const TSegmentation& seg,
	    const mrpt::math::TPose2D& predicted);

	size_t mapSize() const;
	size_t accepted() const { return m_accepted; }
	size_t rejected() const { return m_rejected; }

	struct TMap;  // the returns, their normals and the kd-tree

private:
	void sinceKeyframe(
	    const mrpt::math::TPose2D& pred, double& driven, double& turned) const;
	bool match(
	    const std::vector<mrpt::math::TPoint2D>& pts,
	    const mrpt::math::TPose2D& predicted, double driven, double turned,
	    mrpt::math::TPose2D& out) const;
	void insert(
	    const TFilteredScan& scan, const TSegmentation& seg,
	    const mrpt::math::TPose2D& pose);

	TScanMatcherOptions m_opts;
	std::unique_ptr<TMap> m_map;
	bool m_hasKeyframe = false;
	mrpt::math::TPose2D m_lastKeyframe;  //!< predicted pose there
	size_t m_accepted = 0, m_rejected = 0;
};

}  // namespace gvgmap::laser
