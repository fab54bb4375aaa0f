/* gvgmap: corridor wall tracking (Hayet et al. IROS 2002, section 2, step 0
 * "search for two major line segments -> wall1 and wall2" and the "track
 * wall1 and wall2" line of the main loop; figure 1 (a) and (f)).
 *
 * Conventions (robot frame: x forward, y left):
 *  - heading psi: direction of the corridor bisector in the robot frame,
 *    folded to the forward half-plane, |psi| <= 90 deg. A robot yawed by
 *    +10 deg (counter-clockwise) with respect to the corridor sees the
 *    corridor at psi = -10 deg.
 *  - u = (cos psi, sin psi) is the along-corridor unit vector, n = (-sin psi,
 *    cos psi) the normal pointing to the left wall.
 *  - offset d: signed lateral distance from the bisector to the robot along
 *    n, d > 0 when the robot is left of the bisector. The bisector is the
 *    line {p : n.p = -d}, the left wall (wall1) {n.p = w/2 - d} and the right
 *    wall (wall2) {n.p = -w/2 - d}. Hence dist_left = w/2 - d, dist_right =
 *    w/2 + d and d = (dist_right - dist_left) / 2.
 *  - width w: distance between the two walls.
 *
 * Algorithm:
 *  1. Wall selection (step 0). Every segment longer than min_wall_length is a
 *     candidate; its line gives a folded direction alpha (|alpha - psi_ref| <=
 *     90 deg, psi_ref = predicted heading or 0) and a signed offset c = n.p
 *     (c > 0: left of the robot, c < 0: right). Pairs (left, right) must be
 *     parallel within max_parallel_angle, parallel to the predicted heading
 *     within the same tolerance when tracking, and min_width <= cL - cR <=
 *     max_width. Score = overlap of the two walls along the corridor inside
 *     the window [-near_behind_m, near_ahead_m] + half their lengths inside
 *     it - prediction_weight * |distance to the predicted wall lines|. When
 *     tracking, candidates whose line is individually inside the 2-dof gate
 *     of the predicted wall are preferred; when no pair exists, the best
 *     single wall is used.
 *  2. Prediction (odometry increment (dx, dy, dphi) of the robot expressed
 *     in its previous frame). A point p of the old frame is p' = R(-dphi)(p -
 *     t), t = (dx, dy), in the new frame, so the bisector direction becomes
 *     psi' = psi - dphi and its normal n' = R(-dphi) n. Substituting p =
 *     R(dphi) p' + t in n.p = -d gives n'.p' = -d - n.t, i.e.
 *         d' = d + n.t = d - dx sin(psi) + dy cos(psi),    w' = w.
 *     Jacobian: dd'/dpsi = -(dx cos(psi) + dy sin(psi)) = -u.t. The process
 *     noise grows linearly with the travelled distance and rotation
 *     (random walk: var += k^2 * |motion|).
 *  3. Update with both walls: z = (w, d, psi) = (cL - cR, -(cL + cR) / 2,
 *     (alphaL + alphaR) / 2), H = I, R propagated from the segments'
 *     (theta, rho) covariances plus a noise floor. With one wall of side s
 *     (+1 left, -1 right): z = (alpha, c), h(x) = (psi, s w/2 - d); the
 *     width is a "consider" parameter (Schmidt-Kalman: its gain row is zero
 *     and its variance enters the innovation covariance), so the tracked
 *     width is assumed. Covariance update in Joseph form.
 *  4. Mahalanobis gating: innovations with chi2 > gate_chi2 (two walls, 3
 *     dof) or gate_chi2_one_wall (2 dof) are rejected. After max_rejections
 *     consecutive rejections, the filter re-initialises from the next
 *     two-wall measurement. Without any wall during more than
 *     max_scans_without_walls scans, the estimate becomes invalid.
 */
#pragma once

#include <gvgmap/laser/types.h>
#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/core/bits_math.h>
#include <mrpt/math/CMatrixFixed.h>
#include <mrpt/poses/CPose2D.h>

#include <cstdint>
#include <vector>

namespace gvgmap::laser
{
/** A segment's infinite line expressed against a reference direction:
 * folded direction alpha (|alpha - ref| <= 90 deg) and signed offset c of the
 * line along the left normal (-sin alpha, cos alpha): c > 0 when the line
 * passes left of the robot. cov is the covariance of (alpha, c). */
struct TWallLine
{
	double alpha = 0;                 //!< [rad]
	double c = 0;                     //!< [m]
	mrpt::math::CMatrixDouble22 cov;  //!< of (alpha, c)
};

/** Converts a segment's normal form (theta, rho) into a TWallLine folded
 * within +-90 deg of refDirection. */
TWallLine wallLineFromSegment(const TLineSegment& seg, double refDirection);

/** Adds k*pi to `angle` so that it lies in (ref - pi/2, ref + pi/2]. */
double foldDirection(double angle, double ref);

/** Corridor-aligned coordinates built from a corridor estimate: s along the
 * bisector (forward, 0 at the robot's projection), t lateral (left, 0 on the
 * bisector; the robot is at t = offset, walls at t = +-width/2). */
struct TCorridorFrame
{
	TCorridorFrame() = default;
	explicit TCorridorFrame(const TCorridorEstimate& c);

	mrpt::math::TPoint2D u{1, 0};  //!< along unit vector (robot frame)
	mrpt::math::TPoint2D n{0, 1};  //!< left normal (robot frame)
	double offset = 0;             //!< [m]
	double width = 0;              //!< [m]

	double along(const mrpt::math::TPoint2D& p) const
	{
		return u.x * p.x + u.y * p.y;
	}
	double lateral(const mrpt::math::TPoint2D& p) const
	{
		return n.x * p.x + n.y * p.y + offset;
	}
	/** (s, t) corridor coordinates -> robot frame. */
	mrpt::math::TPoint2D toRobot(double s, double t) const
	{
		return {s * u.x + (t - offset) * n.x, s * u.y + (t - offset) * n.y};
	}
	/** Lateral coordinate of the wall of `side` (+1 left, -1 right). */
	double wallLateral(int side) const { return side * 0.5 * width; }
};

/** Step 0 + tracking of the corridor model (width, offset, heading) by a
 * Kalman filter over the two walls (see the file header). */
class CWallTracker
{
public:
	struct TOptions : public mrpt::config::CLoadableOptions
	{
		void loadFromConfigFile(
		    const mrpt::config::CConfigFileBase& c,
		    const std::string& s) override;
		void saveToConfigFile(
		    mrpt::config::CConfigFileBase& c,
		    const std::string& s) const override;

		/** Wall candidates: minimum segment length [m] (default 1.0) */
		double min_wall_length = 1.0;
		/** Max angle between the two walls and between a wall and the
		 * predicted heading [rad] (ini key max_parallel_angle_deg, default
		 * 15 deg) */
		double max_parallel_angle = mrpt::DEG2RAD(15.0);
		/** Accepted corridor widths [m] (defaults 0.5, 8.0) */
		double min_width = 0.5;
		double max_width = 8.0;
		/** Along-corridor window where walls are scored [m] (defaults 1.0
		 * behind, 5.0 ahead of the robot) */
		double near_behind_m = 1.0;
		double near_ahead_m = 5.0;
		/** Score penalty per metre of distance to the predicted wall lines
		 * [1] (default 2.0) */
		double prediction_weight = 2.0;
		/** Gate on the two-wall innovation (chi2, 3 dof) [1] (default
		 * 11.34, 99 %) */
		double gate_chi2 = 11.34;
		/** Gate on a one-wall innovation (chi2, 2 dof) [1] (default 9.21,
		 * 99 %) */
		double gate_chi2_one_wall = 9.21;
		/** Consecutive rejected scans before re-initialising from the
		 * measurement [scans] (default 5) */
		int max_rejections = 5;
		/** Scans without any wall before the estimate is dropped [scans]
		 * (default 20) */
		int max_scans_without_walls = 20;
		/** Process noise: std accumulated over 1 m of travel (variance grows
		 * linearly with the distance): width [m] (default 0.02), offset [m]
		 * (default 0.02), heading [rad] (ini key heading_std_per_m_deg,
		 * default 1 deg) */
		double width_std_per_m = 0.02;
		double offset_std_per_m = 0.02;
		double heading_std_per_m = mrpt::DEG2RAD(1.0);
		/** Process noise: std accumulated over 1 rad of rotation: offset [m]
		 * (default 0.02), heading [rad] (default 0.05) */
		double offset_std_per_rad = 0.02;
		double heading_std_per_rad = 0.05;
		/** Measurement noise floor added to each wall: std of the line
		 * offset [m] (default 0.01) and direction [rad] (ini key
		 * meas_floor_angle_deg, default 0.5 deg) */
		double meas_floor_offset = 0.01;
		double meas_floor_angle = mrpt::DEG2RAD(0.5);
	};

	/** The result of step 0 on one scan. */
	struct TWallSelection
	{
		int left = -1;   //!< segment index of wall1, or -1
		int right = -1;  //!< segment index of wall2, or -1
		double score = 0;
	};

	CWallTracker() = default;
	explicit CWallTracker(const TOptions& opts) : options(opts) {}

	TOptions options;

	/** Forgets the corridor: the next update initialises from scratch. */
	void reset();

	/** Propagates the model with the robot motion (dx, dy, dphi) expressed
	 * in the robot's previous frame. No-op while the estimate is invalid. */
	void predict(const mrpt::poses::CPose2D& odometryIncrement);

	/** Selects the walls in this scan and corrects the model. Afterwards
	 * estimate().wall1/wall2 are the indices in `segs` of the walls that
	 * were used (-1 when not seen or rejected by the gate).
	 * \return true when a measurement was accepted (or initialised). */
	bool update(const std::vector<TLineSegment>& segs);

	/** Step 0 alone: selects wall1/wall2 in `segs` using the current
	 * prediction when the estimate is valid. */
	TWallSelection selectWalls(const std::vector<TLineSegment>& segs) const;

	const TCorridorEstimate& estimate() const { return m_est; }

	/** Consecutive rejected measurements (diagnostics). */
	int consecutiveRejections() const { return m_rejections; }

	/** The raw (unfiltered) (width, offset, heading) computed from the last
	 * scan's selected walls; width is only meaningful when both walls were
	 * visible, offset assumes the tracked width with one wall. */
	const mrpt::math::CMatrixDouble31& lastMeasurement() const
	{
		return m_lastZ;
	}
	/** Whether the last update() had a measurement (and with how many walls,
	 * 0..2). */
	int lastMeasurementWalls() const { return m_lastWalls; }

private:
	TCorridorEstimate m_est;
	int m_rejections = 0;
	int m_scansWithoutWalls = 0;
	mrpt::math::CMatrixDouble31 m_lastZ;
	int m_lastWalls = 0;

	void initialise(const TWallLine& L, const TWallLine& R);
	void normaliseHeading();
};

}  // namespace gvgmap::laser
