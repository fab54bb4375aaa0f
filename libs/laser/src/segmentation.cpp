#include <gvgmap/laser/segmentation.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/exceptions.h>

#include <cmath>

namespace gvgmap::laser
{
using mrpt::math::TPoint2D;

void TSegmentationOptions::loadFromConfigFile(
    const mrpt::config::CConfigFileBase& c, const std::string& s)
{
	MRPT_LOAD_CONFIG_VAR(split_distance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(split_distance_per_m, double, c, s);
	MRPT_LOAD_CONFIG_VAR(break_distance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(break_angle_factor, double, c, s);
	MRPT_LOAD_CONFIG_VAR(min_points, uint64_t, c, s);
	MRPT_LOAD_CONFIG_VAR(min_length, double, c, s);
	MRPT_LOAD_CONFIG_VAR(merge_rmse, double, c, s);
	MRPT_LOAD_CONFIG_VAR(occlusion_jump, double, c, s);
	MRPT_LOAD_CONFIG_VAR(corner_distance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(sigma_floor, double, c, s);
	ASSERT_GT_(split_distance, 0.0);
	ASSERT_GT_(break_distance, 0.0);
	ASSERT_GE_(min_points, 2U);
	ASSERT_GT_(sigma_floor, 0.0);
}

void TSegmentationOptions::saveToConfigFile(
    mrpt::config::CConfigFileBase& c, const std::string& s) const
{
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    split_distance, "[m] split-and-merge tolerance");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    split_distance_per_m, "[m/m] extra tolerance per metre of range");
	MRPT_SAVE_CONFIG_VAR_COMMENT(break_distance, "[m] cluster break distance");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    break_angle_factor, "cluster break: factor * range * beam step");
	MRPT_SAVE_CONFIG_VAR_COMMENT(min_points, "min inliers per segment");
	MRPT_SAVE_CONFIG_VAR_COMMENT(min_length, "[m] min segment length");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    merge_rmse, "[m] merge neighbours below this rmse");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    occlusion_jump, "[m] next return nearer by this: occluded end");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    corner_distance, "[m] next segment within this: real corner");
	MRPT_SAVE_CONFIG_VAR_COMMENT(sigma_floor, "[m] min per-point noise");
}

TLineSegment fitSegment(
    const std::vector<TScanPoint>& pts, size_t first, size_t last,
    double sigmaFloor)
{
	const size_t n = last - first + 1;
	double mx = 0, my = 0;
	for (size_t i = first; i <= last; i++)
	{
		mx += pts[i].x;
		my += pts[i].y;
	}
	mx /= n;
	my /= n;
	double sxx = 0, syy = 0, sxy = 0;
	for (size_t i = first; i <= last; i++)
	{
		const double dx = pts[i].x - mx, dy = pts[i].y - my;
		sxx += dx * dx;
		syy += dy * dy;
		sxy += dx * dy;
	}
	// Normal direction minimising the orthogonal residuals.
	double theta = 0.5 * std::atan2(-2 * sxy, syy - sxx);
	double rho = mx * std::cos(theta) + my * std::sin(theta);
	if (rho < 0)
	{
		rho = -rho;
		theta += M_PI;
	}
	theta = std::remainder(theta, 2 * M_PI);
	const double c = std::cos(theta), s = std::sin(theta);
	// Along-line coordinate (direction u = (-s, c)).
	double ss = 0, tAlong2 = 0;
	for (size_t i = first; i <= last; i++)
	{
		const double r = pts[i].x * c + pts[i].y * s - rho;
		ss += r * r;
		const double t = -(pts[i].x - mx) * s + (pts[i].y - my) * c;
		tAlong2 += t * t;
	}
	TLineSegment seg;
	seg.theta = theta;
	seg.rho = rho;
	seg.rmse = std::sqrt(ss / n);
	const double sigma2 =
	    std::max(sigmaFloor * sigmaFloor, n > 2 ? ss / (n - 2) : 0.0);
	const double varTheta = sigma2 / std::max(tAlong2, 1e-9);
	const double tc = -mx * s + my * c;  // centroid along the line
	seg.cov(0, 0) = varTheta;
	seg.cov(0, 1) = seg.cov(1, 0) = tc * varTheta;
	seg.cov(1, 1) = sigma2 / n + tc * tc * varTheta;
	auto project = [&](const TScanPoint& p)
	{
		const double r = p.x * c + p.y * s - rho;
		return mrpt::math::TPoint2D(p.x - r * c, p.y - r * s);
	};
	seg.p0 = project(pts[first]);
	seg.p1 = project(pts[last]);
	seg.firstPoint = static_cast<uint32_t>(first);
	seg.lastPoint = static_cast<uint32_t>(last);
	return seg;
}

namespace
{
bool intersectLines(const TLineSegment& a, const TLineSegment& b, TPoint2D& x)
{
	const double ca = std::cos(a.theta), sa = std::sin(a.theta);
	const double cb = std::cos(b.theta), sb = std::sin(b.theta);
	const double det = ca * sb - sa * cb;
	if (std::abs(det) < 0.2)
		return false;  // nearly parallel: no corner
	x.x = (a.rho * sb - b.rho * sa) / det;
	x.y = (ca * b.rho - cb * a.rho) / det;
	return true;
}

struct TSpan
{
	size_t first, last;
};

double chordDistance(
    const TScanPoint& a, const TScanPoint& b, const TScanPoint& p)
{
	const double dx = b.x - a.x, dy = b.y - a.y;
	const double L = std::hypot(dx, dy);
	if (L < 1e-9)
		return std::hypot(p.x - a.x, p.y - a.y);
	return std::abs((p.x - a.x) * dy - (p.y - a.y) * dx) / L;
}

// Iterative end-point fit over one cluster (explicit stack: no recursion).
void splitCluster(
    const std::vector<TScanPoint>& pts, TSpan cl, const TSegmentationOptions& o,
    std::vector<TSpan>& out)
{
	std::vector<TSpan> stack{cl};
	std::vector<TSpan> done;
	while (!stack.empty())
	{
		const TSpan s = stack.back();
		stack.pop_back();
		if (s.last - s.first + 1 < 3)
		{
			done.push_back(s);
			continue;
		}
		double worst = -1;
		size_t worstIdx = s.first;
		for (size_t i = s.first + 1; i < s.last; i++)
		{
			const double d = chordDistance(pts[s.first], pts[s.last], pts[i]);
			const double tol =
			    o.split_distance + o.split_distance_per_m * pts[i].range;
			if (d - tol > worst)
			{
				worst = d - tol;
				worstIdx = i;
			}
		}
		if (worst > 0)
		{
			// Push the right half first so spans pop out in bearing order.
			stack.push_back({worstIdx, s.last});
			stack.push_back({s.first, worstIdx});
		}
		else
			done.push_back(s);
	}
	// Merge consecutive spans (sharing their split point) fitting one line.
	std::vector<TSpan> merged;
	for (const auto& s : done)
	{
		if (!merged.empty() && merged.back().last == s.first)
		{
			const auto f =
			    fitSegment(pts, merged.back().first, s.last, o.sigma_floor);
			if (f.rmse < o.merge_rmse)
			{
				merged.back().last = s.last;
				continue;
			}
		}
		merged.push_back(s);
	}
	// Split points are shared by two spans: give each to the longer side.
	for (size_t i = 0; i + 1 < merged.size(); i++)
		if (merged[i].last == merged[i + 1].first)
		{
			const size_t la = merged[i].last - merged[i].first;
			const size_t lb = merged[i + 1].last - merged[i + 1].first;
			if (la >= lb && lb > 0)
				merged[i + 1].first++;
			else if (la > 0)
				merged[i].last--;
		}
	out.insert(out.end(), merged.begin(), merged.end());
}
}  // namespace

TSegmentation segmentScan(
    const TFilteredScan& scan, const TSegmentationOptions& o)
{
	TSegmentation res;
	const auto& pts = scan.points;
	if (pts.empty())
		return res;
	const double beamStep =
	    scan.numBeams > 1 ? scan.aperture / (scan.numBeams - 1) : 0.01;

	// 1. Clusters.
	std::vector<TSpan> clusters;
	size_t start = 0;
	for (size_t i = 1; i <= pts.size(); i++)
	{
		bool brk = (i == pts.size());
		if (!brk)
		{
			const auto& a = pts[i - 1];
			const auto& b = pts[i];
			const double d = std::hypot(b.x - a.x, b.y - a.y);
			const double lim = std::max(
			    o.break_distance,
			    o.break_angle_factor * std::min(a.range, b.range) * beamStep);
			brk = d > lim || std::abs(b.beam - a.beam) > 2;
		}
		if (brk)
		{
			clusters.push_back({start, i - 1});
			start = i;
		}
	}

	// 2. Split and merge.
	std::vector<TSpan> spans;
	for (const auto& c : clusters)
		splitCluster(pts, c, o, spans);

	// 3. Refit and keep long enough segments.
	std::vector<bool> used(pts.size(), false);
	for (const auto& s : spans)
	{
		if (s.last < s.first || s.last - s.first + 1 < o.min_points)
			continue;
		auto seg = fitSegment(pts, s.first, s.last, o.sigma_floor);
		if (seg.length() < o.min_length)
			continue;
		for (size_t i = s.first; i <= s.last; i++)
			used[i] = true;
		res.segments.push_back(seg);
	}
	for (size_t i = 0; i < pts.size(); i++)
		if (!used[i])
			res.isolatedPoints.emplace_back(pts[i].x, pts[i].y);

	// 4. End-point reliability from the neighbouring returns.
	const auto& segs_ = res.segments;
	size_t k_ = 0;
	// A farther next return lying on the line's extension means the surface
	// goes on, only sampled too sparsely at grazing incidence: not an end.
	auto grazing = [&](const TLineSegment& s, size_t idx, int dir)
	{
		const long j = static_cast<long>(idx) + dir;
		if (j < 0 || j >= static_cast<long>(pts.size()))
			return false;
		const TPoint2D q(pts[j].x, pts[j].y);
		return pts[j].range > pts[idx].range &&
		       std::abs(s.signedDistance(q)) < 3 * o.split_distance;
	};
	auto endType = [&](size_t idx, int dir, const mrpt::math::TPoint2D& endPt,
	                   const TLineSegment* neighbour,
	                   const mrpt::math::TPoint2D* neighbourEnd)
	{
		const long j = static_cast<long>(idx) + dir;
		if (j < 0 || j >= static_cast<long>(pts.size()))
			return TEndpointType::Open;
		if (neighbour && neighbourEnd)
		{
			if ((*neighbourEnd - endPt).norm() < o.corner_distance)
				return TEndpointType::Real;
			// Corner seen at grazing incidence: the two lines meet close to
			// both ends (tolerance grows with the beam spacing).
			TPoint2D x;
			const double tol =
			    o.corner_distance + 4 * pts[idx].range * beamStep;
			if (intersectLines(segs_[k_], *neighbour, x) &&
			    (x - endPt).norm() < tol && (x - *neighbourEnd).norm() < tol)
				return TEndpointType::Real;
		}
		const auto& a = pts[idx];
		const auto& b = pts[j];
		if (std::abs(b.beam - a.beam) > 2)
			return TEndpointType::Open;
		if (b.range < a.range - o.occlusion_jump)
			return TEndpointType::Occluded;
		if (grazing(segs_[k_], idx, dir))
			return TEndpointType::Open;
		return TEndpointType::Real;
	};

	auto& segs = res.segments;
	for (size_t k = 0; k < segs.size(); k++)
	{
		k_ = k;
		const TLineSegment* prev = k > 0 ? &segs[k - 1] : nullptr;
		const TLineSegment* next = k + 1 < segs.size() ? &segs[k + 1] : nullptr;
		segs[k].end0 = endType(
		    segs[k].firstPoint, -1, segs[k].p0, prev,
		    prev ? &prev->p1 : nullptr);
		segs[k].end1 = endType(
		    segs[k].lastPoint, +1, segs[k].p1, next,
		    next ? &next->p0 : nullptr);
	}
	return res;
}

}  // namespace gvgmap::laser
