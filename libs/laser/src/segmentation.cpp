#include <gvgmap/laser/segmentation.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/bits_math.h>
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

// Speed (21 us -> 9 us for a 361-beam scan; the results are bit-identical
// to those of the straightforward version): the chord length of
// split-and-merge is computed once per chord, not per point; the merge test,
// the cluster breaks and the minimum length avoid fits and hypot() calls
// whenever a cheaper bound decides, and fall back to the exact computation
// at the threshold; the trigonometry of each segment is computed once; the
// work vectors are reused from one scan to the next.
namespace
{
/** Centroid and (unnormalised) second central moments of points
 * [first, last]. */
struct TScatter
{
	size_t n = 0;
	double mx = 0, my = 0;
	double sxx = 0, syy = 0, sxy = 0;
};

TScatter scatterOf(
    const std::vector<TScanPoint>& pts, size_t first, size_t last)
{
	TScatter m;
	m.n = last - first + 1;
	for (size_t i = first; i <= last; i++)
	{
		m.mx += pts[i].x;
		m.my += pts[i].y;
	}
	m.mx /= m.n;
	m.my /= m.n;
	for (size_t i = first; i <= last; i++)
	{
		const double dx = pts[i].x - m.mx, dy = pts[i].y - m.my;
		m.sxx += dx * dx;
		m.syy += dy * dy;
		m.sxy += dx * dy;
	}
	return m;
}

/** The total-least-squares line of points [first, last] (normal form, with
 * c = cos(theta), s = sin(theta)) and its sum of squared residuals. */
struct TLineFit
{
	double theta = 0, rho = 0, c = 1, s = 0;
	double ss = 0;
};

TLineFit fitLine(
    const std::vector<TScanPoint>& pts, size_t first, size_t last,
    const TScatter& m)
{
	TLineFit f;
	// Normal direction minimising the orthogonal residuals.
	f.theta = 0.5 * std::atan2(-2 * m.sxy, m.syy - m.sxx);
	f.c = std::cos(f.theta);
	f.s = std::sin(f.theta);
	f.rho = m.mx * f.c + m.my * f.s;
	if (f.rho < 0)
	{
		f.rho = -f.rho;
		f.theta = std::remainder(f.theta + M_PI, 2 * M_PI);
		f.c = std::cos(f.theta);
		f.s = std::sin(f.theta);
	}
	// else: |theta| <= pi/2 already, std::remainder(theta, 2 pi) == theta.
	for (size_t i = first; i <= last; i++)
	{
		const double r = pts[i].x * f.c + pts[i].y * f.s - f.rho;
		f.ss += r * r;
	}
	return f;
}

/** sqrt(ss / n) < maxRmse for the line fit of points [first, last] (the
 * merge test), usually without the fit: the residual of the best line is
 * the smallest eigenvalue of the scatter matrix, in closed form. It decides
 * unless it lies within a margin of the threshold (orders of magnitude above
 * the rounding errors of both ways); there the fit decides. */
bool fitsOneLine(
    const std::vector<TScanPoint>& pts, size_t first, size_t last,
    double maxRmse)
{
	const TScatter m = scatterOf(pts, first, last);
	const double half = 0.5 * (m.sxx - m.syy);
	const double lambdaMin =
	    0.5 * (m.sxx + m.syy) - std::sqrt(half * half + m.sxy * m.sxy);
	const double threshold = m.n * maxRmse * maxRmse;
	const double margin = 1e-6 * threshold + 1e-9 * (m.n + m.sxx + m.syy);
	if (lambdaMin < threshold - margin)
		return true;
	if (lambdaMin > threshold + margin)
		return false;
	return std::sqrt(fitLine(pts, first, last, m).ss / m.n) < maxRmse;
}

TLineSegment segmentFromFit(
    const std::vector<TScanPoint>& pts, size_t first, size_t last,
    const TScatter& m, const TLineFit& f, double sigmaFloor)
{
	const size_t n = m.n;
	const double mx = m.mx, my = m.my, c = f.c, s = f.s, rho = f.rho;
	// Along-line coordinate (direction u = (-s, c)).
	double tAlong2 = 0;
	for (size_t i = first; i <= last; i++)
	{
		const double t = -(pts[i].x - mx) * s + (pts[i].y - my) * c;
		tAlong2 += t * t;
	}
	TLineSegment seg;
	seg.theta = f.theta;
	seg.rho = rho;
	seg.rmse = std::sqrt(f.ss / n);
	const double sigma2 =
	    std::max(sigmaFloor * sigmaFloor, n > 2 ? f.ss / (n - 2) : 0.0);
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
}  // namespace

TLineSegment fitSegment(
    const std::vector<TScanPoint>& pts, size_t first, size_t last,
    double sigmaFloor)
{
	const TScatter m = scatterOf(pts, first, last);
	return segmentFromFit(
	    pts, first, last, m, fitLine(pts, first, last, m), sigmaFloor);
}

namespace
{
/** cos and sin of a segment's normal direction. */
struct TNormal
{
	double c = 1, s = 0;
};

bool intersectLines(
    const TLineSegment& a, const TNormal& na, const TLineSegment& b,
    const TNormal& nb, TPoint2D& x)
{
	const double ca = na.c, sa = na.s;
	const double cb = nb.c, sb = nb.s;
	const double det = ca * sb - sa * cb;
	if (std::abs(det) < 0.2)
		return false;  // nearly parallel: no corner
	x.x = (a.rho * sb - b.rho * sa) / det;
	x.y = (ca * b.rho - cb * a.rho) / det;
	return true;
}

/** std::hypot(dx, dy) > lim. The squared norm decides, except within a
 * relative 1e-9 of lim^2 (far above the rounding errors of either side)
 * where hypot() does. */
bool longerThan(double dx, double dy, double lim)
{
	const double d2 = dx * dx + dy * dy, lim2 = lim * lim;
	if (d2 > lim2 * (1 + 1e-9))
		return true;
	if (d2 < lim2 * (1 - 1e-9))
		return false;
	return std::hypot(dx, dy) > lim;
}

struct TSpan
{
	size_t first, last;
};

/** Distance of points to the chord a-b. */
class CChord
{
public:
	CChord(const TScanPoint& a, const TScanPoint& b)
	    : m_a(a), m_dx(b.x - a.x), m_dy(b.y - a.y), m_L(std::hypot(m_dx, m_dy))
	{
	}
	double distance(const TScanPoint& p) const
	{
		if (m_L < 1e-9)
			return std::hypot(p.x - m_a.x, p.y - m_a.y);
		return std::abs((p.x - m_a.x) * m_dy - (p.y - m_a.y) * m_dx) / m_L;
	}

private:
	const TScanPoint& m_a;
	double m_dx, m_dy, m_L;
};

/** Work vectors of segmentScan(), cleared but not freed between scans (one
 * set per thread). */
struct TWorkspace
{
	std::vector<TSpan> clusters, spans, stack, done, merged;
	std::vector<char> used;
	std::vector<TNormal> normals;
};

/** This thread's workspace. Not inlined: in a shared library every access
 * to a thread_local is a call to __tls_get_addr, once per scan is enough. */
[[gnu::noinline]] TWorkspace& workspace()
{
	thread_local TWorkspace ws;
	return ws;
}

// Iterative end-point fit over one cluster (explicit stack: no recursion).
void splitCluster(
    const std::vector<TScanPoint>& pts, TSpan cl, const TSegmentationOptions& o,
    TWorkspace& ws)
{
	auto& stack = ws.stack;
	auto& done = ws.done;
	stack.assign(1, cl);
	done.clear();
	while (!stack.empty())
	{
		const TSpan s = stack.back();
		stack.pop_back();
		if (s.last - s.first + 1 < 3)
		{
			done.push_back(s);
			continue;
		}
		const CChord chord(pts[s.first], pts[s.last]);
		double worst = -1;
		size_t worstIdx = s.first;
		for (size_t i = s.first + 1; i < s.last; i++)
		{
			const double d = chord.distance(pts[i]);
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
	auto& merged = ws.merged;
	merged.clear();
	for (const auto& s : done)
	{
		if (!merged.empty() && merged.back().last == s.first &&
		    fitsOneLine(pts, merged.back().first, s.last, o.merge_rmse))
		{
			merged.back().last = s.last;
			continue;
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
	ws.spans.insert(ws.spans.end(), merged.begin(), merged.end());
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
	TWorkspace& ws = workspace();

	// 1. Clusters.
	auto& clusters = ws.clusters;
	clusters.clear();
	size_t start = 0;
	for (size_t i = 1; i <= pts.size(); i++)
	{
		bool brk = (i == pts.size());
		if (!brk)
		{
			const auto& a = pts[i - 1];
			const auto& b = pts[i];
			const double lim = std::max(
			    o.break_distance,
			    o.break_angle_factor * std::min(a.range, b.range) * beamStep);
			brk = std::abs(b.beam - a.beam) > 2 ||
			      longerThan(b.x - a.x, b.y - a.y, lim);
		}
		if (brk)
		{
			clusters.push_back({start, i - 1});
			start = i;
		}
	}

	// 2. Split and merge.
	ws.spans.clear();
	for (const auto& c : clusters)
		splitCluster(pts, c, o, ws);

	// 3. Refit and keep long enough segments.
	auto& used = ws.used;
	used.assign(pts.size(), 0);
	auto& normals = ws.normals;
	normals.clear();
	size_t numUsed = 0;
	res.segments.reserve(ws.spans.size());
	for (const auto& s : ws.spans)
	{
		if (s.last < s.first || s.last - s.first + 1 < o.min_points)
			continue;
		// The end points are projections of the first and last points onto
		// the line, hence no farther apart than them: a span shorter than
		// min_length (beyond rounding) needs no fit to be dropped.
		const double chordLength = std::sqrt(
		    mrpt::square(pts[s.last].x - pts[s.first].x) +
		    mrpt::square(pts[s.last].y - pts[s.first].y));
		if (chordLength < o.min_length - 1e-9)
			continue;
		const TScatter m = scatterOf(pts, s.first, s.last);
		const TLineFit f = fitLine(pts, s.first, s.last, m);
		const auto seg =
		    segmentFromFit(pts, s.first, s.last, m, f, o.sigma_floor);
		if (seg.length() < o.min_length)
			continue;
		for (size_t i = s.first; i <= s.last; i++)
			used[i] = 1;
		numUsed += s.last - s.first + 1;
		res.segments.push_back(seg);
		normals.push_back({f.c, f.s});
	}
	res.isolatedPoints.reserve(pts.size() - numUsed);
	for (size_t i = 0; i < pts.size(); i++)
		if (!used[i])
			res.isolatedPoints.emplace_back(pts[i].x, pts[i].y);

	// 4. End-point reliability from the neighbouring returns.
	auto& segs = res.segments;
	// A farther next return lying on the line's extension means the surface
	// goes on, only sampled too sparsely at grazing incidence: not an end.
	auto grazing = [&](size_t k, size_t idx, int dir)
	{
		const long j = static_cast<long>(idx) + dir;
		if (j < 0 || j >= static_cast<long>(pts.size()))
			return false;
		// TLineSegment::signedDistance() with the cos and sin of the fit.
		const double dist =
		    pts[j].x * normals[k].c + pts[j].y * normals[k].s - segs[k].rho;
		return pts[j].range > pts[idx].range &&
		       std::abs(dist) < 3 * o.split_distance;
	};
	// End of segment k at scan point idx, looking in direction dir; nb: the
	// neighbouring segment on that side (-1: none) and nbEnd its facing end.
	auto endType = [&](size_t k, size_t idx, int dir, const TPoint2D& endPt,
	                   long nb, const TPoint2D& nbEnd)
	{
		const long j = static_cast<long>(idx) + dir;
		if (j < 0 || j >= static_cast<long>(pts.size()))
			return TEndpointType::Open;
		if (nb >= 0)
		{
			if ((nbEnd - endPt).norm() < o.corner_distance)
				return TEndpointType::Real;
			// Corner seen at grazing incidence: the two lines meet close to
			// both ends (tolerance grows with the beam spacing).
			TPoint2D x;
			const double tol =
			    o.corner_distance + 4 * pts[idx].range * beamStep;
			if (intersectLines(segs[k], normals[k], segs[nb], normals[nb], x) &&
			    (x - endPt).norm() < tol && (x - nbEnd).norm() < tol)
				return TEndpointType::Real;
		}
		const auto& a = pts[idx];
		const auto& b = pts[j];
		if (std::abs(b.beam - a.beam) > 2)
			return TEndpointType::Open;
		if (b.range < a.range - o.occlusion_jump)
			return TEndpointType::Occluded;
		if (grazing(k, idx, dir))
			return TEndpointType::Open;
		return TEndpointType::Real;
	};
	for (size_t k = 0; k < segs.size(); k++)
	{
		const long prev = static_cast<long>(k) - 1;
		const long next = k + 1 < segs.size() ? static_cast<long>(k) + 1 : -1;
		segs[k].end0 = endType(
		    k, segs[k].firstPoint, -1, segs[k].p0, prev,
		    prev >= 0 ? segs[prev].p1 : segs[k].p0);
		segs[k].end1 = endType(
		    k, segs[k].lastPoint, +1, segs[k].p1, next,
		    next >= 0 ? segs[next].p0 : segs[k].p1);
	}
	return res;
}

}  // namespace gvgmap::laser
