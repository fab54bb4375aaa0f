#include <gvgmap/laser/CWallTracker.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/exceptions.h>
#include <mrpt/math/wrap2pi.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace gvgmap::laser
{
using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;
using Mat2 = Eigen::Matrix2d;
using Vec2 = Eigen::Vector2d;

void CWallTracker::TOptions::loadFromConfigFile(
    const mrpt::config::CConfigFileBase& c, const std::string& s)
{
	MRPT_LOAD_CONFIG_VAR(min_wall_length, double, c, s);
	MRPT_LOAD_HERE_CONFIG_VAR_DEGREES(
	    max_parallel_angle_deg, double, max_parallel_angle, c, s);
	MRPT_LOAD_CONFIG_VAR(min_width, double, c, s);
	MRPT_LOAD_CONFIG_VAR(max_width, double, c, s);
	MRPT_LOAD_CONFIG_VAR(near_behind_m, double, c, s);
	MRPT_LOAD_CONFIG_VAR(near_ahead_m, double, c, s);
	MRPT_LOAD_CONFIG_VAR(prediction_weight, double, c, s);
	MRPT_LOAD_CONFIG_VAR(gate_chi2, double, c, s);
	MRPT_LOAD_CONFIG_VAR(gate_chi2_one_wall, double, c, s);
	MRPT_LOAD_CONFIG_VAR(max_rejections, int, c, s);
	MRPT_LOAD_CONFIG_VAR(max_scans_without_walls, int, c, s);
	MRPT_LOAD_CONFIG_VAR(width_std_per_m, double, c, s);
	MRPT_LOAD_CONFIG_VAR(offset_std_per_m, double, c, s);
	MRPT_LOAD_HERE_CONFIG_VAR_DEGREES(
	    heading_std_per_m_deg, double, heading_std_per_m, c, s);
	MRPT_LOAD_CONFIG_VAR(offset_std_per_rad, double, c, s);
	MRPT_LOAD_CONFIG_VAR(heading_std_per_rad, double, c, s);
	MRPT_LOAD_CONFIG_VAR(meas_floor_offset, double, c, s);
	MRPT_LOAD_HERE_CONFIG_VAR_DEGREES(
	    meas_floor_angle_deg, double, meas_floor_angle, c, s);

	ASSERT_GT_(min_wall_length, 0.0);
	ASSERT_GT_(max_parallel_angle, 0.0);
	ASSERT_LT_(max_parallel_angle, M_PI / 2);
	ASSERT_GT_(min_width, 0.0);
	ASSERT_GT_(max_width, min_width);
	ASSERT_GE_(near_behind_m, 0.0);
	ASSERT_GT_(near_ahead_m, 0.0);
	ASSERT_GE_(prediction_weight, 0.0);
	ASSERT_GT_(gate_chi2, 0.0);
	ASSERT_GT_(gate_chi2_one_wall, 0.0);
	ASSERT_GE_(max_rejections, 0);
	ASSERT_GE_(max_scans_without_walls, 0);
	ASSERT_GE_(width_std_per_m, 0.0);
	ASSERT_GE_(offset_std_per_m, 0.0);
	ASSERT_GE_(heading_std_per_m, 0.0);
	ASSERT_GE_(offset_std_per_rad, 0.0);
	ASSERT_GE_(heading_std_per_rad, 0.0);
	ASSERT_GT_(meas_floor_offset, 0.0);
	ASSERT_GT_(meas_floor_angle, 0.0);
}

void CWallTracker::TOptions::saveToConfigFile(
    mrpt::config::CConfigFileBase& c, const std::string& s) const
{
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    min_wall_length, "Minimum length of a wall segment [m]");
	MRPT_SAVE_CONFIG_VAR_DEGREES_COMMENT(
	    "max_parallel_angle_deg", max_parallel_angle,
	    "Max angle wall/wall and wall/predicted heading [deg]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(min_width, "Minimum corridor width [m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(max_width, "Maximum corridor width [m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    near_behind_m, "Scoring window behind the robot [m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    near_ahead_m, "Scoring window ahead of the robot [m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    prediction_weight,
	    "Score penalty per metre away from the predicted walls [1]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    gate_chi2, "Gate on the two-wall innovation (chi2, 3 dof)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    gate_chi2_one_wall, "Gate on a one-wall innovation (chi2, 2 dof)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    max_rejections, "Consecutive rejections before re-initialising");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    max_scans_without_walls,
	    "Scans without walls before the estimate is dropped");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    width_std_per_m, "Width process noise, std over 1 m of travel [m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    offset_std_per_m, "Offset process noise, std over 1 m of travel [m]");
	MRPT_SAVE_CONFIG_VAR_DEGREES_COMMENT(
	    "heading_std_per_m_deg", heading_std_per_m,
	    "Heading process noise, std over 1 m of travel [deg]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    offset_std_per_rad,
	    "Offset process noise, std over 1 rad of rotation [m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    heading_std_per_rad,
	    "Heading process noise, std over 1 rad of rotation [rad]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    meas_floor_offset, "Measurement noise floor on a wall offset [m]");
	MRPT_SAVE_CONFIG_VAR_DEGREES_COMMENT(
	    "meas_floor_angle_deg", meas_floor_angle,
	    "Measurement noise floor on a wall direction [deg]");
}

double foldDirection(double angle, double ref)
{
	double a = mrpt::math::wrapToPi(angle - ref);
	if (a > M_PI / 2)
		a -= M_PI;
	else if (a <= -M_PI / 2)
		a += M_PI;
	return ref + a;
}

TWallLine wallLineFromSegment(const TLineSegment& seg, double refDirection)
{
	TWallLine L;
	L.alpha = foldDirection(seg.theta + M_PI / 2, refDirection);
	// theta - alpha is +-pi/2: the left normal of alpha is +-(cos, sin)theta
	const double sgn = std::sin(seg.theta - L.alpha) >= 0 ? 1.0 : -1.0;
	L.c = sgn * seg.rho;
	L.cov(0, 0) = seg.cov(0, 0);
	L.cov(0, 1) = L.cov(1, 0) = sgn * seg.cov(0, 1);
	L.cov(1, 1) = seg.cov(1, 1);
	return L;
}

TCorridorFrame::TCorridorFrame(const TCorridorEstimate& c)
    : u{std::cos(c.heading), std::sin(c.heading)},
      n{-std::sin(c.heading), std::cos(c.heading)},
      offset(c.offset),
      width(c.width)
{
}

namespace
{
Mat3 toEigen(const mrpt::math::CMatrixDouble33& m)
{
	Mat3 r;
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			r(i, j) = m(i, j);
	return r;
}
void fromEigen(const Mat3& m, mrpt::math::CMatrixDouble33& r)
{
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			r(i, j) = 0.5 * (m(i, j) + m(j, i));
}
Vec3 stateOf(const TCorridorEstimate& e)
{
	return {e.width, e.offset, e.heading};
}

struct TCandidate
{
	int idx = -1;
	int side = 0;
	TWallLine line;
	bool gated = false;  //!< individually consistent with the prediction
	double predDev = 0;  //!< |c - predicted c| [m]
};

/** Clipped along-corridor extent of a segment along direction psi. */
void alongInterval(
    const TLineSegment& seg, double psi, double lo, double hi, double& a,
    double& b)
{
	const double cu = std::cos(psi), su = std::sin(psi);
	const double s0 = cu * seg.p0.x + su * seg.p0.y;
	const double s1 = cu * seg.p1.x + su * seg.p1.y;
	a = std::max(lo, std::min(s0, s1));
	b = std::min(hi, std::max(s0, s1));
}

Mat2 wallNoise(const TWallLine& L, const CWallTracker::TOptions& o)
{
	Mat2 R;
	R << L.cov(0, 0), L.cov(0, 1), L.cov(1, 0), L.cov(1, 1);
	R(0, 0) += o.meas_floor_angle * o.meas_floor_angle;
	R(1, 1) += o.meas_floor_offset * o.meas_floor_offset;
	return R;
}

/** Two-wall measurement z = (w, d, psi) and its covariance. */
void pairMeasurement(
    const TWallLine& L, const TWallLine& R, const CWallTracker::TOptions& o,
    Vec3& z, Mat3& Rz)
{
	z << L.c - R.c, -0.5 * (L.c + R.c), 0.5 * (L.alpha + R.alpha);
	Eigen::Matrix4d S = Eigen::Matrix4d::Zero();
	S.block<2, 2>(0, 0) = wallNoise(L, o);
	S.block<2, 2>(2, 2) = wallNoise(R, o);
	Eigen::Matrix<double, 3, 4> G;
	// columns: alphaL, cL, alphaR, cR
	G << 0, 1, 0, -1,      //
	    0, -0.5, 0, -0.5,  //
	    0.5, 0, 0.5, 0;
	Rz = G * S * G.transpose();
}

/** One-wall observation model: h(x) = (psi, side*w/2 - d). */
Eigen::Matrix<double, 2, 3> oneWallH(int side)
{
	Eigen::Matrix<double, 2, 3> H;
	H << 0, 0, 1, 0.5 * side, -1, 0;
	return H;
}
}  // namespace

void CWallTracker::reset()
{
	m_est = TCorridorEstimate();
	m_rejections = 0;
	m_scansWithoutWalls = 0;
	m_lastWalls = 0;
	m_lastZ.setZero();
}

void CWallTracker::normaliseHeading()
{
	if (std::abs(m_est.heading) <= M_PI / 2)
		return;
	// Flip the reference direction: left and right swap, d changes sign.
	m_est.heading = mrpt::math::wrapToPi(m_est.heading + M_PI);
	m_est.offset = -m_est.offset;
	std::swap(m_est.wall1, m_est.wall2);
	for (int i = 0; i < 3; i++)
	{
		if (i == 1)
			continue;
		m_est.cov(1, i) = -m_est.cov(1, i);
		m_est.cov(i, 1) = -m_est.cov(i, 1);
	}
}

void CWallTracker::predict(const mrpt::poses::CPose2D& inc)
{
	if (!m_est.valid)
		return;
	const double dx = inc.x(), dy = inc.y(), dphi = inc.phi();
	const double psi = m_est.heading;
	const double cp = std::cos(psi), sp = std::sin(psi);
	const double ut = dx * cp + dy * sp;   // u.t
	const double nt = -dx * sp + dy * cp;  // n.t

	m_est.offset += nt;
	m_est.heading = psi - dphi;

	Mat3 F = Mat3::Identity();
	F(1, 2) = -ut;
	const double dist = std::hypot(dx, dy), rot = std::abs(dphi);
	const auto& o = options;
	Mat3 Q = Mat3::Zero();
	Q(0, 0) = o.width_std_per_m * o.width_std_per_m * dist;
	Q(1, 1) = o.offset_std_per_m * o.offset_std_per_m * dist +
	          o.offset_std_per_rad * o.offset_std_per_rad * rot;
	Q(2, 2) = o.heading_std_per_m * o.heading_std_per_m * dist +
	          o.heading_std_per_rad * o.heading_std_per_rad * rot;
	const Mat3 P = F * toEigen(m_est.cov) * F.transpose() + Q;
	fromEigen(P, m_est.cov);
	normaliseHeading();
}

CWallTracker::TWallSelection CWallTracker::selectWalls(
    const std::vector<TLineSegment>& segs) const
{
	const auto& o = options;
	const bool tracking = m_est.valid;
	const double ref = tracking ? m_est.heading : 0.0;
	const Mat3 P = toEigen(m_est.cov);

	std::vector<TCandidate> cands;
	for (size_t i = 0; i < segs.size(); i++)
	{
		const auto& sg = segs[i];
		if (sg.length() < o.min_wall_length)
			continue;
		TCandidate cd;
		cd.idx = static_cast<int>(i);
		cd.line = wallLineFromSegment(sg, ref);
		if (std::abs(cd.line.c) < 1e-3)
			continue;  // through the robot
		cd.side = cd.line.c > 0 ? +1 : -1;
		if (tracking)
		{
			if (std::abs(cd.line.alpha - ref) > o.max_parallel_angle)
				continue;
			const auto H = oneWallH(cd.side);
			const Vec2 h(
			    m_est.heading, cd.side * 0.5 * m_est.width - m_est.offset);
			const Vec2 y = Vec2(cd.line.alpha, cd.line.c) - h;
			const Mat2 S = H * P * H.transpose() + wallNoise(cd.line, o);
			cd.gated = y.dot(S.ldlt().solve(y)) <= o.gate_chi2_one_wall;
			cd.predDev = std::abs(y(1));
		}
		cands.push_back(cd);
	}

	const double lo = -o.near_behind_m, hi = o.near_ahead_m;
	// Best pair: first among individually gated candidates, then any.
	TWallSelection bestGated, bestAny;
	bool haveGated = false, haveAny = false;
	for (const auto& L : cands)
	{
		if (L.side != +1)
			continue;
		for (const auto& R : cands)
		{
			if (R.side != -1)
				continue;
			if (std::abs(L.line.alpha - R.line.alpha) > o.max_parallel_angle)
				continue;
			const double w = L.line.c - R.line.c;
			if (w < o.min_width || w > o.max_width)
				continue;
			const double psi =
			    tracking ? ref : 0.5 * (L.line.alpha + R.line.alpha);
			double aL, bL, aR, bR;
			alongInterval(segs[L.idx], psi, lo, hi, aL, bL);
			alongInterval(segs[R.idx], psi, lo, hi, aR, bR);
			const double lenL = bL - aL, lenR = bR - aR;
			if (lenL <= 0 || lenR <= 0)
				continue;
			const double overlap =
			    std::max(0.0, std::min(bL, bR) - std::max(aL, aR));
			double score = overlap + 0.5 * (lenL + lenR);
			if (tracking)
				score -= o.prediction_weight * (L.predDev + R.predDev);
			if (L.gated && R.gated && (!haveGated || score > bestGated.score))
			{
				bestGated = {L.idx, R.idx, score};
				haveGated = true;
			}
			if (!haveAny || score > bestAny.score)
			{
				bestAny = {L.idx, R.idx, score};
				haveAny = true;
			}
		}
	}
	if (haveGated)
		return bestGated;

	if (tracking)
	{
		// One wall consistent with the prediction (e.g. a door gap or an
		// outlier on the other side).
		TWallSelection single;
		bool haveSingle = false;
		for (const auto& W : cands)
		{
			if (!W.gated)
				continue;
			double a, b;
			alongInterval(segs[W.idx], ref, lo, hi, a, b);
			if (b - a <= 0)
				continue;
			const double score = (b - a) - o.prediction_weight * W.predDev;
			if (!haveSingle || score > single.score)
			{
				single = TWallSelection();
				(W.side > 0 ? single.left : single.right) = W.idx;
				single.score = score;
				haveSingle = true;
			}
		}
		if (haveSingle)
			return single;
	}
	return haveAny ? bestAny : TWallSelection();
}

void CWallTracker::initialise(const TWallLine& L, const TWallLine& R)
{
	Vec3 z;
	Mat3 Rz;
	pairMeasurement(L, R, options, z, Rz);
	m_est.width = z(0);
	m_est.offset = z(1);
	m_est.heading = z(2);
	fromEigen(Rz, m_est.cov);
	m_est.valid = true;
	m_est.scansTracked = 1;
	m_rejections = 0;
}

bool CWallTracker::update(const std::vector<TLineSegment>& segs)
{
	const auto& o = options;
	m_lastWalls = 0;
	const TWallSelection sel = selectWalls(segs);
	m_est.wall1 = m_est.wall2 = -1;

	const bool both = sel.left >= 0 && sel.right >= 0;
	if (sel.left < 0 && sel.right < 0)
	{
		if (m_est.valid)
		{
			if (++m_scansWithoutWalls > o.max_scans_without_walls)
			{
				m_est.valid = false;
				m_est.scansTracked = 0;
			}
			else
				m_est.scansTracked++;
		}
		return false;
	}
	m_scansWithoutWalls = 0;

	const double ref = m_est.valid ? m_est.heading : 0.0;
	TWallLine L, R;
	if (sel.left >= 0)
		L = wallLineFromSegment(segs[sel.left], ref);
	if (sel.right >= 0)
		R = wallLineFromSegment(segs[sel.right], ref);

	if (!m_est.valid)
	{
		if (!both)
			return false;
		initialise(L, R);
		m_lastZ(0, 0) = m_est.width;
		m_lastZ(1, 0) = m_est.offset;
		m_lastZ(2, 0) = m_est.heading;
		m_lastWalls = 2;
		m_est.wall1 = sel.left;
		m_est.wall2 = sel.right;
		normaliseHeading();
		return true;
	}

	const Vec3 x = stateOf(m_est);
	const Mat3 P = toEigen(m_est.cov);
	Vec3 xNew;
	Mat3 PNew;
	bool accepted = false;
	if (both)
	{
		Vec3 z;
		Mat3 Rz;
		pairMeasurement(L, R, o, z, Rz);
		m_lastZ(0, 0) = z(0);
		m_lastZ(1, 0) = z(1);
		m_lastZ(2, 0) = z(2);
		m_lastWalls = 2;
		Vec3 y = z - x;
		y(2) = mrpt::math::wrapToPi(y(2));
		const Mat3 S = P + Rz;
		const double chi2 = y.dot(S.ldlt().solve(y));
		if (chi2 <= o.gate_chi2)
		{
			const Mat3 K = P * S.inverse();
			const Mat3 IK = Mat3::Identity() - K;
			xNew = x + K * y;
			PNew = IK * P * IK.transpose() + K * Rz * K.transpose();
			accepted = true;
		}
	}
	else
	{
		const int side = sel.left >= 0 ? +1 : -1;
		const TWallLine& W = side > 0 ? L : R;
		const auto H = oneWallH(side);
		const Mat2 Rw = wallNoise(W, o);
		const Vec2 h(x(2), side * 0.5 * x(0) - x(1));
		Vec2 y = Vec2(W.alpha, W.c) - h;
		y(0) = mrpt::math::wrapToPi(y(0));
		m_lastZ(0, 0) = x(0);
		m_lastZ(1, 0) = side * 0.5 * x(0) - W.c;
		m_lastZ(2, 0) = W.alpha;
		m_lastWalls = 1;
		const Mat2 S = H * P * H.transpose() + Rw;
		const double chi2 = y.dot(S.ldlt().solve(y));
		if (chi2 <= o.gate_chi2_one_wall)
		{
			// Schmidt-Kalman: the width is a consider parameter.
			Eigen::Matrix<double, 3, 2> K = P * H.transpose() * S.inverse();
			K.row(0).setZero();
			const Mat3 IKH = Mat3::Identity() - K * H;
			xNew = x + K * y;
			PNew = IKH * P * IKH.transpose() + K * Rw * K.transpose();
			accepted = true;
		}
	}

	if (accepted)
	{
		m_est.width = xNew(0);
		m_est.offset = xNew(1);
		m_est.heading = xNew(2);
		fromEigen(PNew, m_est.cov);
		m_est.wall1 = sel.left;
		m_est.wall2 = sel.right;
		m_est.scansTracked++;
		m_rejections = 0;
		normaliseHeading();
		return true;
	}

	if (both && m_rejections >= o.max_rejections)
	{
		// The corridor changed (or the track was lost): start again.
		initialise(L, R);
		m_est.wall1 = sel.left;
		m_est.wall2 = sel.right;
		normaliseHeading();
		return true;
	}
	m_rejections++;
	m_est.scansTracked++;
	return false;
}

}  // namespace gvgmap::laser
