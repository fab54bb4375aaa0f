#include <gvgmap/gvg/geometry.h>
#include <gvgmap/sim/freeSpace.h>
#include <gvgmap/sim/groundTruthGvg.h>
#include <gvgmap/topo/textIo.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/exceptions.h>

#include <algorithm>
#include <boost/polygon/point_data.hpp>
#include <boost/polygon/segment_data.hpp>
#include <boost/polygon/voronoi.hpp>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace gvgmap::sim
{
using mrpt::math::TPoint2D;

void TTrueGvgOptions::loadFromConfigFile(
    const mrpt::config::CConfigFileBase& c, const std::string& s)
{
	MRPT_LOAD_CONFIG_VAR(robot_radius, double, c, s);
	MRPT_LOAD_CONFIG_VAR(spur_length, double, c, s);
	MRPT_LOAD_CONFIG_VAR(spur_clearance_ratio, double, c, s);
	MRPT_LOAD_CONFIG_VAR(merge_distance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(open_space_clearance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(sample_step, double, c, s);
	MRPT_LOAD_CONFIG_VAR(raster_resolution, double, c, s);
	MRPT_LOAD_CONFIG_VAR(snap_distance, double, c, s);
	ASSERT_GT_(robot_radius, 0.0);
	ASSERT_GE_(spur_length, 0.0);
	ASSERT_GE_(merge_distance, 0.0);
	ASSERT_GT_(sample_step, 0.0);
	ASSERT_GT_(raster_resolution, 0.0);
	ASSERT_GT_(snap_distance, 0.0);
}

void TTrueGvgOptions::saveToConfigFile(
    mrpt::config::CConfigFileBase& c, const std::string& s) const
{
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    robot_radius, "[m] GVG points with less clearance are cut");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    spur_length, "[m] prune leaf branches shorter than this");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    spur_clearance_ratio,
	    "prune leaf branches shorter than this x their clearance drop");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    merge_distance, "[m] junctions joined by a shorter path are one");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    open_space_clearance, "[m] meet-points this clear are open_space");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    sample_step, "[m] discretisation of the Voronoi edges");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    raster_resolution, "[m] cells of the reachability raster");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    snap_distance, "[m] wall end points closer than this are one");
}

std::string trueTypeForDegree(uint32_t degree)
{
	switch (degree)
	{
		case 0:
			return "isolated";
		case 1:
			return "dead_end";
		case 2:
			return "loop";
		case 3:
			return "t_junction";
		case 4:
			return "crossing";
		default:
			return "open_space";
	}
}

namespace
{
namespace bp = boost::polygon;
using IPoint = bp::point_data<int>;
using ISegment = bp::segment_data<int>;
constexpr double kScale = 1e4;  // metres -> integer 0.1 mm

double crossD(const TPoint2D& a, const TPoint2D& b)
{
	return a.x * b.y - a.y * b.x;
}
double dotD(const TPoint2D& a, const TPoint2D& b)
{
	return a.x * b.x + a.y * b.y;
}

TPoint2D toMetres(const IPoint& p)
{
	return {p.x() / kScale, p.y() / kScale};
}

// ---------------------------------------------------------------------------
// 1. Walls -> Voronoi sites
// ---------------------------------------------------------------------------

// End points closer than `tol` become one representative point.
class CPointSnapper
{
public:
	explicit CPointSnapper(double tol) : m_tol(tol) {}
	TPoint2D snap(const TPoint2D& p)
	{
		const auto kx = key(p.x), ky = key(p.y);
		for (long long i = kx - 1; i <= kx + 1; i++)
			for (long long j = ky - 1; j <= ky + 1; j++)
			{
				const auto it = m_grid.find({i, j});
				if (it == m_grid.end())
					continue;
				for (const auto& q : it->second)
					if ((q - p).norm() <= m_tol)
						return q;
			}
		m_grid[{kx, ky}].push_back(p);
		return p;
	}

private:
	long long key(double v) const
	{
		return static_cast<long long>(std::floor(v / m_tol));
	}
	double m_tol;
	std::map<std::pair<long long, long long>, std::vector<TPoint2D>> m_grid;
};

struct TSeg
{
	TPoint2D a, b;
	double minX() const { return std::min(a.x, b.x); }
	double maxX() const { return std::max(a.x, b.x); }
	double minY() const { return std::min(a.y, b.y); }
	double maxY() const { return std::max(a.y, b.y); }
};

// Calls f(i, j) for the pairs whose bounding boxes (grown by tol) overlap.
template <class F>
void forOverlappingPairs(const std::vector<TSeg>& s, double tol, F f)
{
	std::vector<size_t> order(s.size());
	std::iota(order.begin(), order.end(), 0);
	std::sort(
	    order.begin(), order.end(),
	    [&](size_t i, size_t j) { return s[i].minX() < s[j].minX(); });
	for (size_t oi = 0; oi < order.size(); oi++)
	{
		const TSeg& si = s[order[oi]];
		for (size_t oj = oi + 1; oj < order.size(); oj++)
		{
			const TSeg& sj = s[order[oj]];
			if (sj.minX() > si.maxX() + tol)
				break;
			if (sj.minY() > si.maxY() + tol || sj.maxY() < si.minY() - tol)
				continue;
			f(order[oi], order[oj]);
		}
	}
}

long long crossI(const IPoint& o, const IPoint& a, const IPoint& b)
{
	return static_cast<long long>(a.x() - o.x()) * (b.y() - o.y()) -
	       static_cast<long long>(a.y() - o.y()) * (b.x() - o.x());
}

// Do two integer segments share a point other than a common end point?
bool touchBadly(const ISegment& s, const ISegment& t)
{
	const IPoint a = s.low(), b = s.high(), c = t.low(), d = t.high();
	const long long d1 = crossI(a, b, c), d2 = crossI(a, b, d);
	const long long d3 = crossI(c, d, a), d4 = crossI(c, d, b);
	if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) &&
	    ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
		return true;
	// q on the closed segment p-r, given it is collinear with it.
	auto within = [](const IPoint& p, const IPoint& r, const IPoint& q)
	{
		return std::min(p.x(), r.x()) <= q.x() &&
		       q.x() <= std::max(p.x(), r.x()) &&
		       std::min(p.y(), r.y()) <= q.y() &&
		       q.y() <= std::max(p.y(), r.y());
	};
	// An end point on the other segment is fine only if it is one of its end
	// points too (and then the segments must not overlap beyond it).
	auto bad =
	    [&](long long cr, const IPoint& p, const IPoint& r, const IPoint& q)
	{ return cr == 0 && within(p, r, q) && !(q == p || q == r); };
	if (bad(d1, a, b, c) || bad(d2, a, b, d) || bad(d3, c, d, a) ||
	    bad(d4, c, d, b))
		return true;
	if (d1 == 0 && d2 == 0 && s == t)
		return false;  // same segment: removed before, never here
	if (d1 == 0 && d2 == 0)
	{
		// Collinear sharing one end point: overlap if they go the same way.
		const bool share = a == c || a == d || b == c || b == d;
		if (!share)
			return false;
		const IPoint sh = (a == c || a == d) ? a : b;
		const IPoint p = sh == a ? b : a;
		const IPoint q = sh == c ? d : c;
		return static_cast<long long>(p.x() - sh.x()) * (q.x() - sh.x()) +
		           static_cast<long long>(p.y() - sh.y()) * (q.y() - sh.y()) >
		       0;
	}
	return false;
}

std::vector<ISegment> wallSites(
    const TWorld& world, double snapTol, std::vector<std::string>& warnings)
{
	CPointSnapper snapper(snapTol);
	std::vector<TSeg> segs;
	for (const auto& w : world.walls)
	{
		TSeg s{snapper.snap(w.a), snapper.snap(w.b)};
		if ((s.b - s.a).norm() > 0)
			segs.push_back(s);
	}

	// Split points of each segment, by parameter along it.
	std::vector<std::vector<std::pair<double, TPoint2D>>> splits(segs.size());
	auto param = [&](size_t i, const TPoint2D& p)
	{
		const TPoint2D d = segs[i].b - segs[i].a;
		return dotD(p - segs[i].a, d) / d.sqrNorm();
	};
	// Is p inside segment i, away from its end points?
	auto inside = [&](size_t i, const TPoint2D& p)
	{
		const double L = (segs[i].b - segs[i].a).norm();
		const double t = param(i, p);
		return t * L > snapTol && (1 - t) * L > snapTol &&
		       gvg::distancePointSegment(p, segs[i].a, segs[i].b) <= snapTol;
	};
	forOverlappingPairs(
	    segs, snapTol,
	    [&](size_t i, size_t j)
	    {
		    // T contacts and collinear overlaps: an end point on the other.
		    for (const auto& [host, p] :
		         {std::pair<size_t, TPoint2D>{i, segs[j].a},
		          {i, segs[j].b},
		          {j, segs[i].a},
		          {j, segs[i].b}})
			    if (inside(host, p))
				    splits[host].emplace_back(param(host, p), p);
		    // Proper crossings.
		    const TPoint2D di = segs[i].b - segs[i].a,
		                   dj = segs[j].b - segs[j].a;
		    const double den = crossD(di, dj);
		    if (std::abs(den) < 1e-12 * di.norm() * dj.norm())
			    return;
		    const TPoint2D w = segs[j].a - segs[i].a;
		    const double t = crossD(w, dj) / den, u = crossD(w, di) / den;
		    if (t <= 0 || t >= 1 || u <= 0 || u >= 1)
			    return;
		    const TPoint2D x = snapper.snap(segs[i].a + di * t);
		    // (Snapped to a nearby end point, it may lie inside only one.)
		    for (size_t host : {i, j})
			    if (inside(host, x))
				    splits[host].emplace_back(param(host, x), x);
	    });

	auto toInt = [](const TPoint2D& p)
	{
		return IPoint(
		    static_cast<int>(std::lround(p.x * kScale)),
		    static_cast<int>(std::lround(p.y * kScale)));
	};
	auto lessPt = [](const IPoint& a, const IPoint& b)
	{ return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y(); };
	std::vector<ISegment> out;
	for (size_t i = 0; i < segs.size(); i++)
	{
		auto& sp = splits[i];
		std::sort(
		    sp.begin(), sp.end(),
		    [](const auto& x, const auto& y) { return x.first < y.first; });
		std::vector<IPoint> chain{toInt(segs[i].a)};
		for (const auto& s : sp)
			chain.push_back(toInt(s.second));
		chain.push_back(toInt(segs[i].b));
		for (size_t k = 0; k + 1 < chain.size(); k++)
		{
			IPoint p = chain[k], q = chain[k + 1];
			if (p == q)
				continue;
			if (lessPt(q, p))
				std::swap(p, q);
			out.emplace_back(p, q);
		}
	}
	std::sort(
	    out.begin(), out.end(),
	    [&](const ISegment& s, const ISegment& t)
	    {
		    if (s.low() != t.low())
			    return lessPt(s.low(), t.low());
		    return lessPt(s.high(), t.high());
	    });
	out.erase(std::unique(out.begin(), out.end()), out.end());

	// Rounding may still leave overlaps (nearly collinear walls): Boost's
	// input must be clean, so drop the shorter piece of any such pair.
	for (bool again = true; again;)
	{
		again = false;
		std::vector<TSeg> m;
		for (const auto& s : out)
			m.push_back({toMetres(s.low()), toMetres(s.high())});
		std::vector<bool> drop(out.size(), false);
		forOverlappingPairs(
		    m, 0.0,
		    [&](size_t i, size_t j)
		    {
			    if (drop[i] || drop[j] || !touchBadly(out[i], out[j]))
				    return;
			    const size_t d =
			        (m[i].b - m[i].a).norm() < (m[j].b - m[j].a).norm() ? i : j;
			    drop[d] = true;
			    std::ostringstream msg;
			    msg << "wall piece (" << m[d].a.x << "," << m[d].a.y << ")-("
			        << m[d].b.x << "," << m[d].b.y
			        << ") overlaps another after splitting: ignored";
			    warnings.push_back(msg.str());
		    });
		std::vector<ISegment> kept;
		for (size_t i = 0; i < out.size(); i++)
			if (!drop[i])
				kept.push_back(out[i]);
			else
				again = true;
		out.swap(kept);
	}
	return out;
}

// ---------------------------------------------------------------------------
// 2. The kept GVG as a graph of polylines
// ---------------------------------------------------------------------------
struct TGraph
{
	struct TNode
	{
		TPoint2D p;
		double clearance = 0;
	};
	struct TEdge
	{
		int a, b;
		std::vector<TPoint2D> pts;  // from a to b, both included
		double length = 0;
		double minClearance = 0;
		bool alive = true;
		bool visited = false;
	};
	std::vector<TNode> nodes;
	std::vector<TEdge> edges;
	std::vector<std::vector<int>> adj;

	int addNode(const TPoint2D& p, double c)
	{
		nodes.push_back({p, c});
		adj.emplace_back();
		return static_cast<int>(nodes.size()) - 1;
	}
	void addEdge(int a, int b, std::vector<TPoint2D> pts, double minC)
	{
		TEdge e{a, b, std::move(pts), 0, minC};
		for (size_t i = 1; i < e.pts.size(); i++)
			e.length += (e.pts[i] - e.pts[i - 1]).norm();
		edges.push_back(std::move(e));
		adj[a].push_back(static_cast<int>(edges.size()) - 1);
		if (b != a)
			adj[b].push_back(static_cast<int>(edges.size()) - 1);
	}
	int degree(int n) const
	{
		int d = 0;
		for (int e : adj[n])
			if (edges[e].alive)
				d += edges[e].a == edges[e].b ? 2 : 1;
		return d;
	}
	int other(int e, int n) const
	{
		return edges[e].a == n ? edges[e].b : edges[e].a;
	}
	// The alive edge of n other than `except` (n has degree 2).
	int nextEdge(int n, int except) const
	{
		for (int e : adj[n])
			if (edges[e].alive && e != except)
				return e;
		return except;  // self loop
	}
	// Follows degree-2 nodes from n along e; stops at a node of degree != 2
	// or back at n. Returns the edges walked, their length and the end.
	std::vector<int> chain(int n, int e, double& len, int& end) const
	{
		std::vector<int> c;
		int cur = n, ce = e;
		len = 0;
		for (;;)
		{
			c.push_back(ce);
			len += edges[ce].length;
			const int nx = other(ce, cur);
			if (nx == n || degree(nx) != 2 || c.size() > edges.size())
			{
				end = nx;
				return c;
			}
			ce = nextEdge(nx, ce);
			cur = nx;
		}
	}
	// Points of edge e walked from node n.
	void appendPoints(int e, int n, std::vector<TPoint2D>& out) const
	{
		const auto& pts = edges[e].pts;
		const bool fwd = edges[e].a == n;
		for (size_t i = 0; i < pts.size(); i++)
		{
			const TPoint2D& p = fwd ? pts[i] : pts[pts.size() - 1 - i];
			if (out.empty() || (out.back() - p).norm() > 1e-9)
				out.push_back(p);
		}
	}
};

// Union-find.
struct TDisjointSets
{
	std::vector<int> parent;
	explicit TDisjointSets(size_t n) : parent(n)
	{
		std::iota(parent.begin(), parent.end(), 0);
	}
	int find(int i)
	{
		while (parent[i] != i)
			i = parent[i] = parent[parent[i]];
		return i;
	}
	void join(int a, int b) { parent[find(a)] = find(b); }
};

}  // namespace

TTrueGvg computeGroundTruthGvg(const TWorld& world, const TTrueGvgOptions& o)
{
	ASSERT_GT_(o.robot_radius, 0.0);
	ASSERT_GT_(o.sample_step, 0.0);
	TTrueGvg out;
	out.robotRadius = o.robot_radius;
	if (world.walls.empty())
	{
		out.warnings.push_back("the world has no walls");
		return out;
	}
	out.freePoint = defaultFreePoint(world);
	const TWorldRaster raster = rasterizeWorld(world, o.raster_resolution, 1.0);
	const cv::Mat1b reach =
	    reachableFree(raster, out.freePoint, o.robot_radius);
	if (cv::countNonZero(reach) == 0)
	{
		out.warnings.push_back(
		    "no free space a robot of this radius can reach from the free "
		    "point");
		return out;
	}

	// 1. Sites and their Voronoi diagram.
	const std::vector<ISegment> segs =
	    wallSites(world, o.snap_distance, out.warnings);
	if (segs.empty())
		return out;
	bp::voronoi_diagram<double> vd;
	bp::construct_voronoi(segs.begin(), segs.end(), &vd);

	auto sitePoint = [&](const bp::voronoi_cell<double>& c)
	{
		const auto& s = segs[c.source_index()];
		return toMetres(
		    c.source_category() == bp::SOURCE_CATEGORY_SEGMENT_START_POINT
		        ? s.low()
		        : s.high());
	};
	auto siteDistance =
	    [&](const bp::voronoi_cell<double>& c, const TPoint2D& q)
	{
		if (c.contains_point())
			return (q - sitePoint(c)).norm();
		const auto& s = segs[c.source_index()];
		return gvg::distancePointSegment(
		    q, toMetres(s.low()), toMetres(s.high()));
	};

	// 2. The kept pieces of the primary edges.
	TGraph g;
	std::vector<int> vertexNode(vd.num_vertices(), -1);
	{
		size_t k = 0;
		for (auto it = vd.vertices().begin(); it != vd.vertices().end();
		     ++it, ++k)
			it->color(k);
	}
	const double rMin = o.robot_radius - 1e-9;
	for (auto it = vd.edges().begin(); it != vd.edges().end(); ++it)
	{
		const auto& e = *it;
		if (e.color() == 1)
			continue;
		e.color(1);
		e.twin()->color(1);
		if (!e.is_primary() || !e.is_finite())
			continue;  // infinite edges lie outside the walls' hull
		const auto& c1 = *e.cell();
		const auto& c2 = *e.twin()->cell();
		auto clearance = [&](const TPoint2D& q)
		{ return std::min(siteDistance(c1, q), siteDistance(c2, q)); };
		gvg::TVoronoiCurve cu;
		cu.v0 = {e.vertex0()->x(), e.vertex0()->y()};
		cu.v1 = {e.vertex1()->x(), e.vertex1()->y()};
		cu.v0 = cu.v0 * (1.0 / kScale);
		cu.v1 = cu.v1 * (1.0 / kScale);
		// Clearance along a Voronoi edge is convex: both ends too narrow,
		// the whole edge is.
		if (clearance(cu.v0) < rMin && clearance(cu.v1) < rMin)
			continue;
		if (e.is_curved())
		{
			const auto& pc = c1.contains_point() ? c1 : c2;
			const auto& sc = c1.contains_point() ? c2 : c1;
			const auto& s = segs[sc.source_index()];
			cu.setParabola(
			    sitePoint(pc), toMetres(s.low()), toMetres(s.high()));
		}
		auto ok = [&](double s)
		{
			const TPoint2D q = cu.at(s);
			return clearance(q) >= rMin && raster.maskAt(reach, q);
		};
		// Boundary between an ok and a failing parameter.
		auto boundary = [&](double sOk, double sBad)
		{
			for (int i = 0; i < 30; i++)
			{
				const double m = 0.5 * (sOk + sBad);
				(ok(m) ? sOk : sBad) = m;
			}
			return sOk;
		};
		auto nodeAt = [&](double s, int vertexIndex)
		{
			const TPoint2D p = cu.at(s);
			const double c = clearance(p);
			if (vertexIndex < 0)
				return g.addNode(p, c);
			int& n = vertexNode[vertexIndex];
			if (n < 0)
				n = g.addNode(p, c);
			return n;
		};
		const int N = std::max(
		    1, static_cast<int>(std::ceil(cu.approxLength() / o.sample_step)));
		const int vi0 = static_cast<int>(e.vertex0()->color());
		const int vi1 = static_cast<int>(e.vertex1()->color());
		int runStart = -1;
		std::vector<TPoint2D> pts;
		double minC = 0;
		double prevS = 0;
		for (int i = 0; i <= N; i++)
		{
			const double s = double(i) / N;
			const bool cur = ok(s);
			if (cur && runStart < 0)
			{
				const double s0 = i == 0 ? 0.0 : boundary(s, prevS);
				runStart = nodeAt(s0, i == 0 ? vi0 : -1);
				pts = {g.nodes[runStart].p};
				minC = g.nodes[runStart].clearance;
			}
			if (cur && i > 0 && i < N)
			{
				const TPoint2D q = cu.at(s);
				minC = std::min(minC, clearance(q));
				if (cu.parabola)
					pts.push_back(q);
			}
			if (runStart >= 0 && (!cur || i == N))
			{
				const int end =
				    cur ? nodeAt(1.0, vi1) : nodeAt(boundary(prevS, s), -1);
				pts.push_back(g.nodes[end].p);
				minC = std::min(minC, g.nodes[end].clearance);
				if (end != runStart)
					g.addEdge(runStart, end, pts, minC);
				runStart = -1;
			}
			prevS = s;
		}
	}

	// 3. Prune spurs, repeatedly. The nodes of a pruned chain (not its
	// junction end) are gone; a node left with no branch otherwise is an
	// isolated meet-point.
	std::vector<bool> removed(g.nodes.size(), false);
	for (int iter = 0; iter < 1000; iter++)
	{
		std::vector<int> prune;
		for (size_t n = 0; n < g.nodes.size(); n++)
		{
			const int ni = static_cast<int>(n);
			if (g.degree(ni) != 1)
				continue;
			const int e = g.nextEdge(ni, -1);
			double len;
			int end;
			const auto c = g.chain(ni, e, len, end);
			if (g.degree(end) < 3)
				continue;
			const double drop = g.nodes[end].clearance - g.nodes[n].clearance;
			if (len < o.spur_length || len < o.spur_clearance_ratio * drop)
			{
				prune.insert(prune.end(), c.begin(), c.end());
				int cur = ni;
				for (int k : c)
				{
					removed[cur] = true;
					cur = g.other(k, cur);
				}
			}
		}
		if (prune.empty())
			break;
		for (int c : prune)
			g.edges[c].alive = false;
	}

	// 4. Junction vertices joined by short paths are one meet-point.
	const int numNodes = static_cast<int>(g.nodes.size());
	TDisjointSets groups(g.nodes.size());
	std::vector<bool> isMeet(g.nodes.size(), false);
	for (int n = 0; n < numNodes; n++)
	{
		const int d = g.degree(n);
		isMeet[n] = d != 2 && (d > 0 || (!removed[n] && !g.adj[n].empty()));
	}
	for (int n = 0; n < numNodes; n++)
	{
		if (g.degree(n) < 3)
			continue;
		for (int e : g.adj[n])
		{
			if (!g.edges[e].alive)
				continue;
			double len;
			int end;
			g.chain(n, e, len, end);
			if (g.degree(end) >= 3 && len < o.merge_distance)
				groups.join(n, end);
		}
	}

	// 5. Meet-points and the chains between them.
	struct TMeet
	{
		int node;  // member with the largest clearance
		bool loop = false;
	};
	std::vector<TMeet> meets;
	std::map<int, int> meetOfRoot;  // group root -> index in meets
	for (int n = 0; n < numNodes; n++)
	{
		if (!isMeet[n])
			continue;
		const int r = groups.find(n);
		auto it = meetOfRoot.find(r);
		if (it == meetOfRoot.end())
		{
			meetOfRoot[r] = static_cast<int>(meets.size());
			meets.push_back({n});
		}
		else if (
		    g.nodes[n].clearance > g.nodes[meets[it->second].node].clearance)
			meets[it->second].node = n;
	}
	auto meetOf = [&](int n) { return meetOfRoot.at(groups.find(n)); };
	struct TChainEdge
	{
		int from, to;
		std::vector<TPoint2D> pts;
		double minC;
	};
	std::vector<TChainEdge> chains;
	auto walk = [&](int start, int e, TChainEdge& c)
	{
		double len;
		int end;
		const auto ch = g.chain(start, e, len, end);
		c.pts.clear();
		c.minC = g.nodes[start].clearance;
		int cur = start;
		for (int k : ch)
		{
			g.edges[k].visited = true;
			g.appendPoints(k, cur, c.pts);
			c.minC = std::min(c.minC, g.edges[k].minClearance);
			cur = g.other(k, cur);
		}
		return std::make_pair(end, len);
	};
	for (int n = 0; n < numNodes; n++)
	{
		if (!isMeet[n])
			continue;
		for (int e : g.adj[n])
		{
			if (!g.edges[e].alive || g.edges[e].visited)
				continue;
			TChainEdge c;
			const auto [end, len] = walk(n, e, c);
			const int m0 = meetOf(n), m1 = meetOf(end);
			if (m0 == m1 && g.degree(n) >= 3 && g.degree(end) >= 3 &&
			    len < o.merge_distance)
				continue;  // inside a merged meet-point
			c.from = m0;
			c.to = m1;
			chains.push_back(std::move(c));
		}
	}
	// Cycles left: rings with no vertex of degree != 2.
	for (size_t e = 0; e < g.edges.size(); e++)
	{
		if (!g.edges[e].alive || g.edges[e].visited)
			continue;
		// Collect the ring's nodes, start at the clearest one.
		int best = g.edges[e].a, cur = g.edges[e].a, ce = static_cast<int>(e);
		for (size_t guard = 0; guard <= g.edges.size(); guard++)
		{
			cur = g.other(ce, cur);
			if (g.nodes[cur].clearance > g.nodes[best].clearance)
				best = cur;
			if (cur == g.edges[e].a)
				break;
			ce = g.nextEdge(cur, ce);
		}
		meets.push_back({best, true});
		const int m = static_cast<int>(meets.size()) - 1;
		TChainEdge c;
		walk(best, g.nextEdge(best, -1), c);
		c.from = c.to = m;
		chains.push_back(std::move(c));
	}

	// 6. Output, numbered by position.
	std::vector<int> order(meets.size());
	std::iota(order.begin(), order.end(), 0);
	auto key = [&](int m)
	{
		const TPoint2D& p = g.nodes[meets[m].node].p;
		return std::make_pair(std::round(p.x * 1e6), std::round(p.y * 1e6));
	};
	std::sort(
	    order.begin(), order.end(),
	    [&](int a, int b) { return key(a) < key(b); });
	std::vector<uint32_t> idOf(meets.size());
	for (size_t i = 0; i < order.size(); i++)
		idOf[order[i]] = static_cast<uint32_t>(i);
	out.meetPoints.resize(meets.size());
	for (size_t m = 0; m < meets.size(); m++)
	{
		auto& mp = out.meetPoints[idOf[m]];
		mp.id = idOf[m];
		mp.position = g.nodes[meets[m].node].p;
		mp.clearance = g.nodes[meets[m].node].clearance;
	}
	for (auto& c : chains)
	{
		TTrueEdge te;
		te.from = idOf[c.from];
		te.to = idOf[c.to];
		const TPoint2D pf = out.meetPoints[te.from].position;
		const TPoint2D pt = out.meetPoints[te.to].position;
		if (c.pts.empty() || (c.pts.front() - pf).norm() > 1e-9)
			c.pts.insert(c.pts.begin(), pf);
		if ((c.pts.back() - pt).norm() > 1e-9 || c.pts.size() < 2)
			c.pts.push_back(pt);
		if (te.from > te.to)
		{
			std::swap(te.from, te.to);
			std::reverse(c.pts.begin(), c.pts.end());
		}
		te.polyline = std::move(c.pts);
		for (size_t i = 1; i < te.polyline.size(); i++)
			te.length += (te.polyline[i] - te.polyline[i - 1]).norm();
		te.min_clearance = c.minC;
		out.meetPoints[te.from].degree++;
		out.meetPoints[te.to].degree++;
		out.edges.push_back(std::move(te));
	}
	std::sort(
	    out.edges.begin(), out.edges.end(),
	    [](const TTrueEdge& a, const TTrueEdge& b)
	    {
		    return std::tie(a.from, a.to, a.length) <
		           std::tie(b.from, b.to, b.length);
	    });
	for (size_t i = 0; i < out.edges.size(); i++)
		out.edges[i].id = static_cast<uint32_t>(i);
	for (size_t m = 0; m < meets.size(); m++)
	{
		auto& mp = out.meetPoints[idOf[m]];
		if (meets[m].loop)
			mp.type = "loop";
		else if (
		    mp.degree >= 5 ||
		    (mp.degree != 2 && mp.clearance >= o.open_space_clearance))
			mp.type = "open_space";
		else
			mp.type = trueTypeForDegree(mp.degree);
	}
	return out;
}

// ---------------------------------------------------------------------------
// JSON
// ---------------------------------------------------------------------------
std::string trueGvgToJson(const TTrueGvg& g)
{
	using topo::jsonNumber;
	using topo::jsonQuote;
	// Polylines at 0.1 mm: plenty for a ground truth, and compact.
	auto coord = [](double v) { return jsonNumber(std::round(v * 1e4) / 1e4); };
	std::ostringstream s;
	s << "{\n  \"meet_points\": [";
	for (size_t i = 0; i < g.meetPoints.size(); i++)
	{
		const auto& m = g.meetPoints[i];
		s << (i ? ",\n" : "\n") << "    {\"id\": " << m.id
		  << ", \"x\": " << jsonNumber(m.position.x)
		  << ", \"y\": " << jsonNumber(m.position.y)
		  << ", \"type\": " << jsonQuote(m.type) << ", \"degree\": " << m.degree
		  << ", \"clearance\": " << jsonNumber(m.clearance) << "}";
	}
	s << (g.meetPoints.empty() ? "]" : "\n  ]") << ",\n  \"edges\": [";
	for (size_t i = 0; i < g.edges.size(); i++)
	{
		const auto& e = g.edges[i];
		s << (i ? ",\n" : "\n") << "    {\"id\": " << e.id
		  << ", \"from\": " << e.from << ", \"to\": " << e.to
		  << ", \"length\": " << jsonNumber(e.length)
		  << ", \"min_clearance\": " << jsonNumber(e.min_clearance)
		  << ", \"polyline\": [";
		for (size_t k = 0; k < e.polyline.size(); k++)
			s << (k ? ", [" : "[") << coord(e.polyline[k].x) << ", "
			  << coord(e.polyline[k].y) << "]";
		s << "]}";
	}
	s << (g.edges.empty() ? "]" : "\n  ]") << ",\n  \"free_point\": ["
	  << jsonNumber(g.freePoint.x) << ", " << jsonNumber(g.freePoint.y)
	  << "],\n  \"robot_radius\": " << jsonNumber(g.robotRadius)
	  << ",\n  \"warnings\": [";
	for (size_t i = 0; i < g.warnings.size(); i++)
		s << (i ? ", " : "") << jsonQuote(g.warnings[i]);
	s << "]\n}\n";
	return s.str();
}

namespace
{
using json = nlohmann::json;

// Typed access to a ground-truth JSON, errors naming the file and key.
struct TJsonReader
{
	std::string file;

	[[noreturn]] void fail(
	    const std::string& path, const std::string& why) const
	{
		throw std::runtime_error(file + ": " + path + ": " + why);
	}
	const json& member(
	    const json& obj, const std::string& key, const std::string& path) const
	{
		const std::string p = path.empty() ? key : path + "." + key;
		if (!obj.is_object())
			fail(path, "not an object");
		const auto it = obj.find(key);
		if (it == obj.end())
			fail(p, "missing");
		return *it;
	}
	double number(const json& v, const std::string& path) const
	{
		if (!v.is_number())
			fail(path, "not a number");
		return v.get<double>();
	}
	double number(
	    const json& obj, const std::string& key, const std::string& path) const
	{
		return number(member(obj, key, path), path + "." + key);
	}
	uint32_t index(
	    const json& obj, const std::string& key, const std::string& path) const
	{
		const json& v = member(obj, key, path);
		if (!v.is_number_unsigned() || v.get<uint64_t>() > UINT32_MAX)
			fail(path + "." + key, "not a non-negative integer");
		return static_cast<uint32_t>(v.get<uint64_t>());
	}
	const json& array(
	    const json& obj, const std::string& key, const std::string& path) const
	{
		const json& v = member(obj, key, path);
		if (!v.is_array())
			fail(path + "." + key, "not an array");
		return v;
	}
	TPoint2D point(const json& v, const std::string& path) const
	{
		if (!v.is_array() || v.size() != 2)
			fail(path, "not an [x, y] pair");
		return {number(v[0], path + "[0]"), number(v[1], path + "[1]")};
	}
};
}  // namespace

namespace
{
json parseObjectFile(const std::string& file)
{
	std::ifstream f(file);
	if (!f)
		throw std::runtime_error(file + ": cannot open");
	json root;
	try
	{
		root = json::parse(f);
	}
	catch (const json::exception& e)
	{
		throw std::runtime_error(file + ": not valid JSON: " + e.what());
	}
	if (!root.is_object())
		TJsonReader{file}.fail("(top level)", "not an object");
	return root;
}
}  // namespace

namespace
{
TTruthScene sceneOf(const json& root, const TJsonReader& r);
}  // namespace

TTrueGvg readGroundTruthGvg(const std::string& file, TTruthScene* scene)
{
	const json root = parseObjectFile(file);
	const TJsonReader r{file};
	if (scene)
		*scene = sceneOf(root, r);
	const json& gv = r.member(root, "gvg", "");
	TTrueGvg g;
	const json& mps = r.array(gv, "meet_points", "gvg");
	for (size_t i = 0; i < mps.size(); i++)
	{
		const std::string p = "gvg.meet_points[" + std::to_string(i) + "]";
		const json& m = mps[i];
		TTrueMeetPoint mp;
		mp.id = r.index(m, "id", p);
		if (mp.id != i)
			r.fail(
			    p + ".id", "is " + std::to_string(mp.id) + ", expected " +
			                   std::to_string(i) +
			                   " (ids are the array positions)");
		mp.position = {r.number(m, "x", p), r.number(m, "y", p)};
		const json& t = r.member(m, "type", p);
		if (!t.is_string())
			r.fail(p + ".type", "not a string");
		mp.type = t.get<std::string>();
		mp.degree = r.index(m, "degree", p);
		mp.clearance = r.number(m, "clearance", p);
		g.meetPoints.push_back(mp);
	}
	const json& es = r.array(gv, "edges", "gvg");
	for (size_t i = 0; i < es.size(); i++)
	{
		const std::string p = "gvg.edges[" + std::to_string(i) + "]";
		const json& e = es[i];
		TTrueEdge te;
		te.id = r.index(e, "id", p);
		if (te.id != i)
			r.fail(
			    p + ".id", "is " + std::to_string(te.id) + ", expected " +
			                   std::to_string(i) +
			                   " (ids are the array positions)");
		te.from = r.index(e, "from", p);
		te.to = r.index(e, "to", p);
		for (const auto& [k, v] : {std::pair{"from", te.from}, {"to", te.to}})
			if (v >= g.meetPoints.size())
				r.fail(
				    p + "." + k, "no meet-point with id " + std::to_string(v));
		te.length = r.number(e, "length", p);
		te.min_clearance = r.number(e, "min_clearance", p);
		const json& pl = r.array(e, "polyline", p);
		for (size_t k = 0; k < pl.size(); k++)
			te.polyline.push_back(
			    r.point(pl[k], p + ".polyline[" + std::to_string(k) + "]"));
		g.edges.push_back(std::move(te));
	}
	if (gv.contains("free_point"))
		g.freePoint = r.point(gv["free_point"], "gvg.free_point");
	if (gv.contains("robot_radius"))
		g.robotRadius = r.number(gv["robot_radius"], "gvg.robot_radius");
	if (gv.contains("warnings") && gv["warnings"].is_array())
		for (const auto& w : gv["warnings"])
			if (w.is_string())
				g.warnings.push_back(w.get<std::string>());
	return g;
}

namespace
{
TTruthScene sceneOf(const json& root, const TJsonReader& r)
{
	TTruthScene scene;
	if (root.contains("world") && root["world"].contains("walls"))
	{
		const json& ws = r.array(root["world"], "walls", "world");
		for (size_t i = 0; i < ws.size(); i++)
		{
			const std::string p = "world.walls[" + std::to_string(i) + "]";
			if (!ws[i].is_array() || ws[i].size() != 4)
				r.fail(p, "not an [ax, ay, bx, by] wall");
			scene.walls.emplace_back(
			    TPoint2D(
			        r.number(ws[i][0], p + "[0]"),
			        r.number(ws[i][1], p + "[1]")),
			    TPoint2D(
			        r.number(ws[i][2], p + "[2]"),
			        r.number(ws[i][3], p + "[3]")));
		}
	}
	if (root.contains("poses"))
	{
		const json& ps = r.array(root, "poses", "");
		for (size_t i = 0; i < ps.size(); i++)
		{
			const std::string p = "poses[" + std::to_string(i) + "]";
			scene.path.emplace_back(
			    r.number(ps[i], "x", p), r.number(ps[i], "y", p),
			    r.number(ps[i], "yaw", p));
		}
	}
	return scene;
}
}  // namespace

std::vector<TPoint2D> sampleWalls(const TTruthScene& scene, double step)
{
	if (!(step > 0))
		throw std::invalid_argument("sampleWalls: step must be > 0");
	std::vector<TPoint2D> out;
	for (const auto& [a, b] : scene.walls)
	{
		const double len = (b - a).norm();
		const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
		for (int k = 0; k <= n; k++)
			out.push_back(a + (b - a) * (static_cast<double>(k) / n));
	}
	return out;
}

}  // namespace gvgmap::sim
