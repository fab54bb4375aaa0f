#include <gvgmap/laser/CScanMatcher.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/exceptions.h>

#include <Eigen/Dense>
#include <cmath>
#include <nanoflann.hpp>
#include <unordered_map>

namespace gvgmap::laser
{
using mrpt::math::TPoint2D;
using mrpt::math::TPose2D;

void TScanMatcherOptions::loadFromConfigFile(
    const mrpt::config::CConfigFileBase& c, const std::string& s)
{
	MRPT_LOAD_CONFIG_VAR(enabled, bool, c, s);
	MRPT_LOAD_CONFIG_VAR(correct_heading, bool, c, s);
	MRPT_LOAD_CONFIG_VAR(keyframe_distance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(keyframe_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(cell, double, c, s);
	MRPT_LOAD_CONFIG_VAR(max_range, double, c, s);
	MRPT_LOAD_CONFIG_VAR(max_pair_distance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(point_sigma, double, c, s);
	MRPT_LOAD_CONFIG_VAR(iterations, uint64_t, c, s);
	MRPT_LOAD_CONFIG_VAR(min_pairs, uint64_t, c, s);
	MRPT_LOAD_CONFIG_VAR(odometry_sigma_per_m, double, c, s);
	MRPT_LOAD_CONFIG_VAR(odometry_sigma_floor, double, c, s);
	MRPT_LOAD_CONFIG_VAR(odometry_heading_sigma_deg_per_m, double, c, s);
	MRPT_LOAD_CONFIG_VAR(odometry_heading_sigma_floor_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(max_correction_sigmas, double, c, s);
	ASSERT_GT_(cell, 0.0);
	ASSERT_GT_(point_sigma, 0.0);
	ASSERT_GT_(odometry_sigma_floor, 0.0);
	ASSERT_GT_(odometry_heading_sigma_floor_deg, 0.0);
}

void TScanMatcherOptions::saveToConfigFile(
    mrpt::config::CConfigFileBase& c, const std::string& s) const
{
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    enabled, "correct the pose by scan-to-map matching");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    correct_heading, "also the heading (false: the walls' heading)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    keyframe_distance, "[m] match and insert a scan this often");
	MRPT_SAVE_CONFIG_VAR_COMMENT(keyframe_deg, "[deg] ... or after this turn");
	MRPT_SAVE_CONFIG_VAR_COMMENT(cell, "[m] one map return per cell");
	MRPT_SAVE_CONFIG_VAR_COMMENT(max_range, "[m] farther returns unused");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    max_pair_distance, "[m] scan point to map point pairing");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    point_sigma, "[m] point-to-line residual noise");
	MRPT_SAVE_CONFIG_VAR_COMMENT(iterations, "Gauss-Newton iterations");
	MRPT_SAVE_CONFIG_VAR_COMMENT(min_pairs, "fewer pairs: no correction");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    odometry_sigma_per_m, "[m/m] odometry prior between keyframes");
	MRPT_SAVE_CONFIG_VAR_COMMENT(odometry_sigma_floor, "[m] its floor");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    odometry_heading_sigma_deg_per_m, "[deg/m] heading prior");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    odometry_heading_sigma_floor_deg, "[deg] its floor");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    max_correction_sigmas, "corrections beyond this many sigmas rejected");
}

// The map: returns (map frame), the unit normal of the wall each lies on
// (its segment's line), a cell index, and a kd-tree.
struct CScanMatcher::TMap
{
	std::vector<TPoint2D> pts;
	std::vector<TPoint2D> normals;
	std::unordered_map<int64_t, uint32_t> cells;

	// nanoflann dataset interface
	size_t kdtree_get_point_count() const { return pts.size(); }
	double kdtree_get_pt(size_t i, size_t d) const
	{
		return d == 0 ? pts[i].x : pts[i].y;
	}
	template <class B>
	bool kdtree_get_bbox(B&) const
	{
		return false;
	}

	using Tree = nanoflann::KDTreeSingleIndexAdaptor<
	    nanoflann::L2_Simple_Adaptor<double, TMap>, TMap, 2, uint32_t>;
	std::unique_ptr<Tree> tree;
	size_t treeSize = 0;

	void rebuild()
	{
		tree = std::make_unique<Tree>(
		    2, *this, nanoflann::KDTreeSingleIndexAdaptorParams(10));
		tree->buildIndex();
		treeSize = pts.size();
	}
	// Nearest map point to p within maxDist, or -1.
	int nearest(const TPoint2D& p, double maxDist) const
	{
		if (!tree || treeSize == 0)
			return -1;
		uint32_t idx = 0;
		double d2 = 0;
		nanoflann::KNNResultSet<double, uint32_t> rs(1);
		rs.init(&idx, &d2);
		const double q[2] = {p.x, p.y};
		tree->findNeighbors(rs, q, nanoflann::SearchParams());
		return rs.size() > 0 && d2 <= maxDist * maxDist ? static_cast<int>(idx)
		                                                : -1;
	}
};

CScanMatcher::CScanMatcher(const TScanMatcherOptions& o)
    : m_opts(o), m_map(std::make_unique<TMap>())
{
}
CScanMatcher::~CScanMatcher() = default;

size_t CScanMatcher::mapSize() const
{
	return m_map->pts.size();
}

void CScanMatcher::sinceKeyframe(
    const TPose2D& pred, double& driven, double& turned) const
{
	driven = turned = 0;
	if (!m_hasKeyframe)
		return;
	driven = std::hypot(pred.x - m_lastKeyframe.x, pred.y - m_lastKeyframe.y);
	turned = std::abs(mrpt::math::wrapToPi(pred.phi - m_lastKeyframe.phi));
}

bool CScanMatcher::due(const TPose2D& pred) const
{
	if (!m_opts.enabled)
		return false;
	double driven, turned;
	sinceKeyframe(pred, driven, turned);
	return !m_hasKeyframe || driven >= m_opts.keyframe_distance ||
	       turned >= mrpt::DEG2RAD(m_opts.keyframe_deg);
}

TPose2D CScanMatcher::update(
    const TFilteredScan& scan, const TSegmentation& seg, const TPose2D& pred)
{
	double driven, turned;
	sinceKeyframe(pred, driven, turned);
	std::vector<TPoint2D> pts;
	pts.reserve(scan.points.size());
	for (const auto& p : scan.points)
		if (p.range <= m_opts.max_range)
			pts.emplace_back(p.x, p.y);
	TPose2D pose = pred;
	if (m_hasKeyframe)
	{
		TPose2D corrected;
		if (match(pts, pred, driven, turned, corrected))
		{
			pose = corrected;
			m_accepted++;
		}
		else
			m_rejected++;
	}
	insert(scan, seg, pose);
	m_lastKeyframe = pose;
	m_hasKeyframe = true;
	return pose;
}

bool CScanMatcher::match(
    const std::vector<TPoint2D>& pts, const TPose2D& pred, double driven,
    double turned, TPose2D& out) const
{
	const auto& M = *m_map;
	if (M.pts.empty())
		return false;
	// The prior: what the odometry drifts between keyframes.
	const double sXY =
	    m_opts.odometry_sigma_floor + m_opts.odometry_sigma_per_m * driven;
	const double sPhi = mrpt::DEG2RAD(
	    m_opts.odometry_heading_sigma_floor_deg +
	    m_opts.odometry_heading_sigma_deg_per_m * driven +
	    mrpt::RAD2DEG(0.03 * turned));
	Eigen::Matrix3d priorInfo = Eigen::Matrix3d::Zero();
	priorInfo(0, 0) = priorInfo(1, 1) = 1.0 / (sXY * sXY);
	// The heading is CWallHeading's (a few hundredths of a degree from
	// long walls): held, unless told otherwise.
	priorInfo(2, 2) = m_opts.correct_heading ? 1.0 / (sPhi * sPhi) : 1e12;
	const double w = 1.0 / (m_opts.point_sigma * m_opts.point_sigma);

	Eigen::Vector3d x(pred.x, pred.y, pred.phi);
	const Eigen::Vector3d x0 = x;
	size_t pairs = 0;
	for (uint32_t it = 0; it < m_opts.iterations; it++)
	{
		Eigen::Matrix3d H = priorInfo;
		Eigen::Vector3d b = priorInfo * (x - x0);
		const double c = std::cos(x[2]), s = std::sin(x[2]);
		// Pairs farther than this are outliers (tightened as it converges).
		const double gate = it == 0 ? m_opts.max_pair_distance
		                            : std::max(
		                                  3 * m_opts.point_sigma,
		                                  m_opts.max_pair_distance / (it + 1));
		pairs = 0;
		for (const auto& p : pts)
		{
			const TPoint2D q(
			    x[0] + c * p.x - s * p.y, x[1] + s * p.x + c * p.y);
			const int k = M.nearest(q, m_opts.max_pair_distance);
			if (k < 0)
				continue;
			const TPoint2D& n = M.normals[k];
			const TPoint2D& m = M.pts[k];
			const double r = n.x * (q.x - m.x) + n.y * (q.y - m.y);
			if (std::abs(r) > gate)
				continue;
			// d q / d phi
			const double dqx = -s * p.x - c * p.y, dqy = c * p.x - s * p.y;
			const Eigen::Vector3d J(n.x, n.y, n.x * dqx + n.y * dqy);
			H += w * J * J.transpose();
			b += w * J * r;
			pairs++;
		}
		if (pairs < m_opts.min_pairs)
			return false;
		const Eigen::Vector3d dx = H.ldlt().solve(-b);
		x += dx;
		if (dx.head<2>().norm() < 1e-4 && std::abs(dx[2]) < 1e-5)
			break;
	}
	const Eigen::Vector3d d = x - x0;
	if (std::hypot(d[0], d[1]) > m_opts.max_correction_sigmas * sXY ||
	    std::abs(d[2]) > m_opts.max_correction_sigmas * sPhi)
		return false;
	out = TPose2D(x[0], x[1], mrpt::math::wrapToPi(x[2]));
	return true;
}

void CScanMatcher::insert(
    const TFilteredScan& scan, const TSegmentation& seg, const TPose2D& pose)
{
	auto& M = *m_map;
	const double c = std::cos(pose.phi), s = std::sin(pose.phi);
	for (const auto& sg : seg.segments)
	{
		// The wall's normal, map frame.
		const TPoint2D normal(
		    std::cos(sg.theta + pose.phi), std::sin(sg.theta + pose.phi));
		for (uint32_t i = sg.firstPoint;
		     i <= sg.lastPoint && i < scan.points.size(); i++)
		{
			const auto& p = scan.points[i];
			if (p.range > m_opts.max_range)
				continue;
			const TPoint2D q(
			    pose.x + c * p.x - s * p.y, pose.y + s * p.x + c * p.y);
			const auto cx = static_cast<int64_t>(std::floor(q.x / m_opts.cell));
			const auto cy = static_cast<int64_t>(std::floor(q.y / m_opts.cell));
			const int64_t key = (cx << 32) ^ (cy & 0xffffffff);
			if (!M.cells.emplace(key, static_cast<uint32_t>(M.pts.size()))
			         .second)
				continue;
			M.pts.push_back(q);
			M.normals.push_back(normal);
		}
	}
	// Rebuilt when it grew by a tenth (a few per second of new ground).
	if (M.pts.size() > M.treeSize + M.treeSize / 10 + 50)
		M.rebuild();
}

}  // namespace gvgmap::laser
