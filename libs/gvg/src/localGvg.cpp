#include <gvgmap/gvg/geometry.h>
#include <gvgmap/gvg/localGvg.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/exceptions.h>

#include <algorithm>
#include <boost/polygon/point_data.hpp>
#include <boost/polygon/segment_data.hpp>
#include <boost/polygon/voronoi.hpp>
#include <cmath>
#include <numeric>

#include "refinedCircles.h"

namespace gvgmap::gvg
{
using mrpt::math::TPoint2D;

void TLocalGvgOptions::loadFromConfigFile(
    const mrpt::config::CConfigFileBase& c, const std::string& s)
{
	MRPT_LOAD_CONFIG_VAR(min_clearance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(spur_length, double, c, s);
	MRPT_LOAD_CONFIG_VAR(spur_clearance_ratio, double, c, s);
	MRPT_LOAD_CONFIG_VAR(merge_distance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(point_spacing, double, c, s);
	MRPT_LOAD_CONFIG_VAR(max_range, double, c, s);
	MRPT_LOAD_CONFIG_VAR(visibility_margin, double, c, s);
	MRPT_LOAD_CONFIG_VAR(exit_direction_length, double, c, s);
	MRPT_LOAD_CONFIG_VAR(dead_end_clearance, double, c, s);
	ASSERT_GT_(min_clearance, 0.0);
	ASSERT_GT_(max_range, min_clearance);
	ASSERT_GE_(spur_length, 0.0);
}

void TLocalGvgOptions::saveToConfigFile(
    mrpt::config::CConfigFileBase& c, const std::string& s) const
{
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    min_clearance, "[m] GVG points nearer to obstacles are dropped");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    spur_length, "[m] prune closed leaf branches shorter than this");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    spur_clearance_ratio,
	    "prune closed leaves shorter than this x their clearance drop");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    point_spacing, "[m] thinning of isolated returns");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    merge_distance, "[m] merge meet-points joined by a shorter branch");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    max_range, "[m] ignore obstacles farther than this");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    visibility_margin, "[m] seen-free margin before the scan's returns");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    exit_direction_length, "[m] branch length giving an exit bearing");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    dead_end_clearance, "[m] closed leaf with this clearance: dead end");
}

namespace
{
namespace bp = boost::polygon;
using IPoint = bp::point_data<int>;
using ISegment = bp::segment_data<int>;
constexpr double kScale = 1000.0;  // metres -> integer millimetres
// [m] merged vertices nearer than this are one junction (a crossing's two
// Voronoi vertices; the ground truth merges within 0.3 m too)
constexpr double kSameVertex = 0.3;

IPoint toInt(const TPoint2D& p)
{
	return IPoint(
	    static_cast<int>(std::lround(p.x * kScale)),
	    static_cast<int>(std::lround(p.y * kScale)));
}
TPoint2D toMetres(double x, double y)
{
	return {x / kScale, y / kScale};
}
TPoint2D toMetres(const IPoint& p)
{
	return toMetres(p.x(), p.y());
}

long long cross(const IPoint& o, const IPoint& a, const IPoint& b)
{
	return static_cast<long long>(a.x() - o.x()) * (b.y() - o.y()) -
	       static_cast<long long>(a.y() - o.y()) * (b.x() - o.x());
}

// True when the segments share any point other than a common end point.
bool badIntersection(const ISegment& s, const ISegment& t)
{
	const IPoint a = s.low(), b = s.high(), c = t.low(), d = t.high();
	// Disjoint bounding boxes: no common point (most pairs of a scan).
	if (std::max(a.x(), b.x()) < std::min(c.x(), d.x()) ||
	    std::max(c.x(), d.x()) < std::min(a.x(), b.x()) ||
	    std::max(a.y(), b.y()) < std::min(c.y(), d.y()) ||
	    std::max(c.y(), d.y()) < std::min(a.y(), b.y()))
		return false;
	const bool shareEnd = a == c || a == d || b == c || b == d;
	const long long d1 = cross(a, b, c), d2 = cross(a, b, d);
	const long long d3 = cross(c, d, a), d4 = cross(c, d, b);
	if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) &&
	    ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
		return true;  // proper crossing
	if (shareEnd)
	{
		// Only a collinear overlap beyond the shared end point is a problem.
		if (d1 != 0 || d2 != 0)
			return false;
		const IPoint sh = (a == c || a == d) ? a : b;
		const IPoint p = sh == a ? b : a;
		const IPoint q = sh == c ? d : c;
		return static_cast<long long>(p.x() - sh.x()) * (q.x() - sh.x()) +
		           static_cast<long long>(p.y() - sh.y()) * (q.y() - sh.y()) >
		       0;
	}
	auto onSeg = [](const IPoint& p, const IPoint& q, const IPoint& r)
	{
		return std::min(p.x(), q.x()) <= r.x() &&
		       r.x() <= std::max(p.x(), q.x()) &&
		       std::min(p.y(), q.y()) <= r.y() &&
		       r.y() <= std::max(p.y(), q.y());
	};
	return (d1 == 0 && onSeg(a, b, c)) || (d2 == 0 && onSeg(a, b, d)) ||
	       (d3 == 0 && onSeg(c, d, a)) || (d4 == 0 && onSeg(c, d, b));
}

/** atan2(y, x) within 1.2e-5 rad (measured over the whole circle; the
 * polynomial of atan on [0, 1] is Abramowitz & Stegun 4.4.49). */
double approxAtan2(double y, double x)
{
	const double ax = std::abs(x), ay = std::abs(y);
	const double hi = std::max(ax, ay), lo = std::min(ax, ay);
	const double z = hi > 0 ? lo / hi : 0.0, z2 = z * z;
	double t =
	    z * (0.9998660 +
	         z2 * (-0.3302995 +
	               z2 * (0.1801410 + z2 * (-0.0851330 + z2 * 0.0208351))));
	if (ay > ax)
		t = M_PI_2 - t;
	if (x < 0)
		t = M_PI - t;
	return y < 0 ? -t : t;
}

// Is p (robot frame) in the free space seen by the scan?
struct TVisibility
{
	TVisibility(const laser::TFilteredScan& s, double margin_, double maxRange_)
	    : scan(s), margin(margin_), maxRange(maxRange_)
	{
		fast = !s.freeRange.empty() && s.beamStep != 0;
		if (!fast)
			return;
		invStep = 1 / s.beamStep;
		tol = kError / std::abs(s.beamStep);
		last = static_cast<long>(s.freeRange.size()) - 1;
		maxF = static_cast<double>(s.freeRange.size()) - 0.5;
		turn = s.beamsPerTurnIfWide();  // as freeRangeAt()
	}
	bool operator()(const TPoint2D& p) const
	{
		const double dx = p.x - scan.sensorX, dy = p.y - scan.sensorY;
		const double r = std::sqrt(dx * dx + dy * dy);
		if (r > maxRange)
			return false;
		if (r < 0.05)
			return true;
		return r < freeRangeTowards(dx, dy) - margin;
	}

private:
	/** Bound on the error of the approximate bearing [rad]: 4x that of
	 * approxAtan2(), far above the rounding errors (1e-15) of either way. */
	static constexpr double kError = 5e-5;
	const laser::TFilteredScan& scan;
	double margin, maxRange;
	bool fast = false;
	double invStep = 0, tol = 0, maxF = 0, turn = 0;  // tol: kError in beams
	long last = 0;

	/** scan.freeRangeAt(std::atan2(dy, dx)), exactly, mostly without atan2
	 * and remainder (~10 % of computeLocalGvg): the beam pair is found from
	 * an approximate bearing whenever its error cannot change the pair;
	 * near a beam boundary the exact computation decides. */
	double freeRangeTowards(double dx, double dy) const
	{
		if (fast)
		{
			double d = approxAtan2(dy, dx) - scan.firstBeamBearing;
			if (d > M_PI)
				d -= 2 * M_PI;
			else if (d < -M_PI)
				d += 2 * M_PI;
			// Not near the wrap of std::remainder(., 2 pi) at +-pi.
			if (std::abs(d) < M_PI - 2 * kError)
			{
				// freeRangeAt(): beams floor(f) and the next, clamped; 0
				// outside [-0.5, n - 0.5].
				double f = d * invStep;
				if (f + tol < -0.5)
					f += turn;
				if (f + tol < -0.5 || f - tol > maxF)
					return 0;
				if (f - tol >= -0.5 && f + tol <= maxF)
				{
					const long i = f > 0 ? static_cast<long>(f) : 0;
					if ((i == 0 || f - tol >= static_cast<double>(i)) &&
					    (i == last || f + tol < static_cast<double>(i + 1)))
					{
						const auto& fr = scan.freeRange;
						return std::min(fr[i], fr[std::min(i + 1, last)]);
					}
				}
			}
		}
		return scan.freeRangeAt(std::atan2(dy, dx));
	}
};

/** A Voronoi site in metres: the point a (== b) or the segment a-b. */
struct TSite
{
	TPoint2D a, b;
	bool point = true;
	double distance(const TPoint2D& q) const
	{
		if (point)
		{
			const TPoint2D d = q - a;
			return std::sqrt(d.x * d.x + d.y * d.y);
		}
		return distancePointSegment(q, a, b);
	}
};

struct TGraph
{
	struct TNode
	{
		TPoint2D p;
		double clearance = 0;
		bool open = false;  // leaf where the GVG leaves the seen region
		bool leaf = false;  // created by cutting an edge
	};
	struct TEdge
	{
		int a, b;
		double length;
		bool alive = true;
	};
	/** The edge ids of a node, in creation order. */
	struct TAdjacency
	{
		const int *first, *last;
		const int* begin() const { return first; }
		const int* end() const { return last; }
	};
	std::vector<TNode> nodes;
	std::vector<TEdge> edges;

	void clear()
	{
		nodes.clear();
		edges.clear();
	}
	int addNode(const TNode& n)
	{
		nodes.push_back(n);
		return static_cast<int>(nodes.size()) - 1;
	}
	void addEdge(int a, int b)
	{
		if (a == b)
			return;
		edges.push_back({a, b, (nodes[a].p - nodes[b].p).norm()});
	}
	/** Builds the adjacency once all edges are added: one array for all the
	 * nodes (a vector per node cost an allocation per node). */
	void buildAdjacency()
	{
		const size_t n = nodes.size();
		m_start.assign(n + 1, 0);
		for (const auto& e : edges)
		{
			m_start[e.a + 1]++;
			m_start[e.b + 1]++;
		}
		for (size_t i = 0; i < n; i++)
			m_start[i + 1] += m_start[i];
		m_degree.resize(n);
		for (size_t i = 0; i < n; i++)
			m_degree[i] = m_start[i + 1] - m_start[i];
		m_adj.resize(m_start[n]);
		m_fill.assign(m_start.begin(), m_start.end() - 1);
		for (size_t k = 0; k < edges.size(); k++)
		{
			m_adj[m_fill[edges[k].a]++] = static_cast<int>(k);
			m_adj[m_fill[edges[k].b]++] = static_cast<int>(k);
		}
	}
	TAdjacency adj(int n) const
	{
		return {m_adj.data() + m_start[n], m_adj.data() + m_start[n + 1]};
	}
	/** Alive edges at node n. */
	int degree(int n) const { return m_degree[n]; }
	void kill(int e)
	{
		if (!edges[e].alive)
			return;
		edges[e].alive = false;
		m_degree[edges[e].a]--;
		m_degree[edges[e].b]--;
	}
	int other(int e, int n) const
	{
		return edges[e].a == n ? edges[e].b : edges[e].a;
	}

private:
	std::vector<int> m_start, m_adj, m_fill, m_degree;
};

/** Everything computeLocalGvg() allocates, cleared but not freed between
 * calls (one set per thread): ~20% of its time was malloc and free. */
struct TWorkspace
{
	TRefinedVoronoiBuilder builder;  // see refinedCircles.h
	bp::voronoi_diagram<double> vd;
	std::vector<ISegment> segs;
	std::vector<IPoint> points;
	std::vector<TPoint2D> pointM;                     // points, metres
	std::vector<std::pair<TPoint2D, TPoint2D>> segM;  // segs, metres
	TGraph g;
	std::vector<int> vertexNode;
	std::vector<double> vertexClearance;
	std::vector<int> prune, junctions, group, parent;
	std::vector<std::vector<int>> groups;
};

/** This thread's workspace. Not inlined: in a shared library every access
 * to a thread_local is a call to __tls_get_addr, once per scan is enough. */
[[gnu::noinline]] TWorkspace& workspace()
{
	thread_local TWorkspace ws;
	return ws;
}
}  // namespace

TLocalGvg computeLocalGvg(
    const laser::TFilteredScan& scan, const laser::TSegmentation& seg,
    const TLocalGvgOptions& o)
{
	TLocalGvg out;
	const TPoint2D sensor(scan.sensorX, scan.sensorY);
	TWorkspace& ws = workspace();

	// 1. Sites, in integer mm, free of intersections (Boost's requirement).
	auto& segs = ws.segs;
	auto& points = ws.points;
	segs.clear();
	points.clear();
	for (const auto& s : seg.segments)
	{
		if (std::min((s.p0 - sensor).norm(), (s.p1 - sensor).norm()) >
		    o.max_range)
			continue;
		const IPoint a = toInt(s.p0), b = toInt(s.p1);
		if (a == b)
			points.push_back(a);
		else
			segs.emplace_back(a, b);
	}
	// The first bad pair (in i, j order) loses a segment, until none is left.
	// A pair's verdict does not depend on the others, so after a drop the
	// scan goes on from that pair, not from the first one.
	for (size_t i = 0; i < segs.size(); i++)
		for (size_t j = i + 1; j < segs.size();)
		{
			if (!badIntersection(segs[i], segs[j]))
			{
				j++;
				continue;
			}
			// Keep the longer one; the shorter becomes its end points.
			const auto len = [](const ISegment& s)
			{
				return std::hypot(
				    double(s.high().x() - s.low().x()),
				    double(s.high().y() - s.low().y()));
			};
			const size_t drop = len(segs[i]) < len(segs[j]) ? i : j;
			points.push_back(segs[drop].low());
			points.push_back(segs[drop].high());
			segs.erase(segs.begin() + drop);
			if (drop == i)
				j = i + 1;  // a new segs[i]: all its pairs are unchecked
		}
	// Isolated returns (clutter) thinned to one every point_spacing along
	// the scan: denser points add Voronoi work, not obstacles.
	TPoint2D lastKept(1e9, 1e9);
	for (const auto& p : seg.isolatedPoints)
		if ((p - sensor).norm() <= o.max_range &&
		    (p - lastKept).norm() >= o.point_spacing)
		{
			points.push_back(toInt(p));
			lastKept = p;
		}
	auto& segM = ws.segM;
	segM.clear();
	for (const auto& s : segs)
		segM.emplace_back(toMetres(s.low()), toMetres(s.high()));
	// Points must not lie on segments nor repeat.
	std::sort(
	    points.begin(), points.end(),
	    [](const IPoint& a, const IPoint& b)
	    { return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y(); });
	points.erase(std::unique(points.begin(), points.end()), points.end());
	constexpr double kOnSegment = 0.005;  // [m]
	constexpr int kBoxMargin = 10;  // [mm] > kOnSegment: farther is not on it
	points.erase(
	    std::remove_if(
	        points.begin(), points.end(),
	        [&](const IPoint& p)
	        {
		        const TPoint2D pm = toMetres(p);
		        for (size_t k = 0; k < segs.size(); k++)
		        {
			        const ISegment& s = segs[k];
			        // Cheap integer rejection before the exact distance.
			        if (p.x() + kBoxMargin <
			                std::min(s.low().x(), s.high().x()) ||
			            p.x() - kBoxMargin >
			                std::max(s.low().x(), s.high().x()) ||
			            p.y() + kBoxMargin <
			                std::min(s.low().y(), s.high().y()) ||
			            p.y() - kBoxMargin >
			                std::max(s.low().y(), s.high().y()))
				        continue;
			        if (distancePointSegment(
			                pm, segM[k].first, segM[k].second) < kOnSegment)
				        return true;
		        }
		        return false;
	        }),
	    points.end());
	out.numSites = points.size() + segs.size();
	if (out.numSites < 2)  // two walls already have a bisector
		return out;
	auto& pointM = ws.pointM;
	pointM.clear();
	for (const auto& p : points)
		pointM.push_back(toMetres(p));

	// What construct_voronoi() does, with the builder and diagram of the
	// workspace.
	auto& vd = ws.vd;
	ws.builder.clear();
	vd.clear();
	bp::insert(points.begin(), points.end(), &ws.builder);
	bp::insert(segs.begin(), segs.end(), &ws.builder);
	ws.builder.construct(&vd);

	// The site of a cell.
	auto siteOf = [&](const bp::voronoi_cell<double>& c)
	{
		const size_t i = c.source_index();
		if (c.source_category() == bp::SOURCE_CATEGORY_SINGLE_POINT)
			return TSite{pointM[i], pointM[i], true};
		const auto& s = segM[i - points.size()];
		if (!c.contains_point())
			return TSite{s.first, s.second, false};
		const TPoint2D& p =
		    c.source_category() == bp::SOURCE_CATEGORY_SEGMENT_START_POINT
		        ? s.first
		        : s.second;
		return TSite{p, p, true};
	};
	const TVisibility visible(scan, o.visibility_margin, o.max_range);

	// 2. Graph of the kept GVG: accepted vertices + cut leaves.
	TGraph& g = ws.g;
	g.clear();
	auto& vertexNode = ws.vertexNode;
	auto& vertexClearance = ws.vertexClearance;
	vertexNode.assign(vd.num_vertices(), -1);
	vertexClearance.assign(vd.num_vertices(), 0);
	{
		size_t k = 0;
		for (auto it = vd.vertices().begin(); it != vd.vertices().end();
		     ++it, ++k)
		{
			it->color(k);
			const TPoint2D p = toMetres(it->x(), it->y());
			const double c = siteOf(*it->incident_edge()->cell()).distance(p);
			vertexClearance[k] = c;
			if (c >= o.min_clearance && visible(p))
				vertexNode[k] = g.addNode({p, c, false, false});
		}
	}
	constexpr double kStep = 0.25;  // [m] sampling of edges for the checks
	// Keeps the parts of the Voronoi edge `cu` (straight or parabolic) that
	// are seen free with enough clearance; n0/n1 are the accepted nodes of
	// its vertices (-1 if none). Cut ends become leaves, "open" when the cut
	// is due to visibility (the GVG goes on out of sight). A parabola keeps
	// a node per sample so its polyline follows the curve.
	auto addPiece = [&](const TVoronoiCurve& cu, int n0, int n1,
	                    const bp::voronoi_edge<double>& e, bool singleRun)
	{
		// Only the part within sight range can be seen free.
		double s0, s1;
		if (!cu.clipToDisc(sensor, o.max_range + kStep, s0, s1))
			return;
		if (n0 >= 0)
			s0 = 0;
		if (n1 >= 0)
			s1 = 1;
		const TSite siteA = siteOf(*e.cell()),
		            siteB = siteOf(*e.twin()->cell());
		const double L = cu.approxLength(s0, s1);
		const int steps = std::max(1, static_cast<int>(std::ceil(L / kStep)));
		int runStart = -1;  // node at the start of the current run
		TPoint2D lastP = cu.at(s0);
		double lastC = 0;
		bool prevVisibilityFail = false;
		for (int i = 0; i <= steps; i++)
		{
			const TPoint2D q = cu.at(s0 + (s1 - s0) * double(i) / steps);
			const double c = std::min(siteA.distance(q), siteB.distance(q));
			// An accepted vertex is kept whatever its sample: no visibility
			// test there. Elsewhere visibility only matters where the
			// clearance is enough.
			const bool atNode = (i == 0 && n0 >= 0) || (i == steps && n1 >= 0);
			const bool vis = !atNode && c >= o.min_clearance && visible(q);
			const bool firstFails = i == 0 && !(n0 >= 0 || vis);
			if (singleRun && firstFails)
				return;
			const bool ok = atNode || (vis && c >= o.min_clearance);
			if (ok && runStart < 0)
			{
				runStart =
				    (i == 0 && n0 >= 0)
				        ? n0
				        : g.addNode({q, c, i > 0 && prevVisibilityFail, true});
			}
			else if (ok && cu.parabola && i < steps)
			{
				const int mid = g.addNode({q, c, false, false});
				g.addEdge(runStart, mid);
				runStart = mid;
			}
			else if (!ok && runStart >= 0)
			{
				const int leaf = g.addNode(
				    {lastP, lastC, !vis && c >= o.min_clearance, true});
				g.addEdge(runStart, leaf);
				runStart = -1;
				if (singleRun)
					return;
			}
			prevVisibilityFail = !ok && !vis && c >= o.min_clearance;
			lastP = q;
			lastC = c;
		}
		if (runStart >= 0)
		{
			const int end =
			    n1 >= 0 ? n1 : g.addNode({cu.at(s1), lastC, false, true});
			g.addEdge(runStart, end);
		}
	};
	for (auto it = vd.edges().begin(); it != vd.edges().end(); ++it)
	{
		const auto& e = *it;
		if (e.color() == 1 || !e.is_primary())
			continue;
		e.color(1);
		e.twin()->color(1);
		const auto* v0 = e.vertex0();
		const auto* v1 = e.vertex1();
		if (v0 && v1)
		{
			// Clearance along a Voronoi edge (line or parabola) peaks at its
			// ends: both ends too narrow, the whole edge is.
			if (vertexClearance[v0->color()] < o.min_clearance &&
			    vertexClearance[v1->color()] < o.min_clearance)
				continue;
			TVoronoiCurve cu;
			cu.v0 = toMetres(v0->x(), v0->y());
			cu.v1 = toMetres(v1->x(), v1->y());
			if (e.is_curved())
			{
				const auto& pc =
				    e.cell()->contains_point() ? *e.cell() : *e.twin()->cell();
				const auto& sc =
				    e.cell()->contains_point() ? *e.twin()->cell() : *e.cell();
				const TSite focus = siteOf(pc), directrix = siteOf(sc);
				cu.setParabola(focus.a, directrix.a, directrix.b);
			}
			addPiece(
			    cu, vertexNode[v0->color()], vertexNode[v1->color()], e, false);
			continue;
		}
		// Infinite edge: only between two point sites (Boost guarantees it).
		const auto* v = v0 ? v0 : v1;
		if (!v)
			continue;
		if (!e.cell()->contains_point() || !e.twin()->cell()->contains_point())
			continue;
		const TPoint2D p1 = siteOf(*e.cell()).a;
		const TPoint2D p2 = siteOf(*e.twin()->cell()).a;
		TPoint2D d(p1.y - p2.y, p2.x - p1.x);  // Boost's orientation rule
		if (!v0)
			d = d * -1.0;
		const double L = d.norm();
		if (L < 1e-9)
			continue;
		TVoronoiCurve ray;
		ray.v0 = toMetres(v->x(), v->y());
		ray.v1 = ray.v0 + d * (o.max_range / L);
		addPiece(
		    ray, vertexNode[v->color()], -1, e,
		    true);  // beyond the sites' hull: one run at most
	}
	g.buildAdjacency();

	// 3. Prune closed short spurs, repeatedly.
	// Follows degree-2 nodes from n through edge e: the length and end node
	// of the chain, its edges appended to `chain` if given.
	auto chainFrom =
	    [&](int n, int e, double& len, int& endNode, std::vector<int>* chain)
	{
		int cur = n, ce = e;
		len = 0;
		for (size_t count = 1;; count++)
		{
			if (chain)
				chain->push_back(ce);
			len += g.edges[ce].length;
			const int nx = g.other(ce, cur);
			if (g.degree(nx) != 2 || count > g.edges.size())
			{
				endNode = nx;
				break;
			}
			int next = -1;
			for (int e2 : g.adj(nx))
				if (g.edges[e2].alive && e2 != ce)
					next = e2;
			cur = nx;
			ce = next;
		}
	};
	// A spur runs into a corner: its clearance falls quickly (a 90 deg corner
	// loses 1/sqrt(2) m of clearance per metre), unlike a real branch.
	auto& prune = ws.prune;
	for (int iter = 0; iter < 8; iter++)
	{
		prune.clear();
		for (size_t n = 0; n < g.nodes.size(); n++)
		{
			if (g.degree(static_cast<int>(n)) != 1 || g.nodes[n].open)
				continue;
			int e = -1;
			for (int e2 : g.adj(static_cast<int>(n)))
				if (g.edges[e2].alive)
					e = e2;
			double len;
			int end;
			const size_t chainStart = prune.size();
			chainFrom(static_cast<int>(n), e, len, end, &prune);
			bool spur = false;
			if (g.degree(end) >= 3)
			{
				const double drop =
				    g.nodes[end].clearance - g.nodes[n].clearance;
				spur =
				    len < o.spur_length || len < o.spur_clearance_ratio * drop;
			}
			if (!spur)
				prune.resize(chainStart);
		}
		if (prune.empty())
			break;
		for (int c : prune)
			g.kill(c);
	}

	// 4. Meet-points: degree >= 3, merged across short chains.
	auto& junctions = ws.junctions;
	junctions.clear();
	for (size_t n = 0; n < g.nodes.size(); n++)
		if (g.degree(static_cast<int>(n)) >= 3)
			junctions.push_back(static_cast<int>(n));
	auto& group = ws.group;
	auto& parent = ws.parent;
	group.assign(g.nodes.size(), -1);
	parent.resize(junctions.size());
	std::iota(parent.begin(), parent.end(), 0);
	auto find = [&](int i)
	{
		while (parent[i] != i)
			i = parent[i] = parent[parent[i]];
		return i;
	};
	for (size_t i = 0; i < junctions.size(); i++)
		group[junctions[i]] = static_cast<int>(i);
	for (size_t i = 0; i < junctions.size(); i++)
		for (int e : g.adj(junctions[i]))
		{
			if (!g.edges[e].alive)
				continue;
			double len;
			int end;
			chainFrom(junctions[i], e, len, end, nullptr);
			if (group[end] >= 0 && len < o.merge_distance)
				parent[find(static_cast<int>(i))] = find(group[end]);
		}
	// Members of each union-find root, in junction order (inner vectors
	// keep their capacity from call to call).
	auto& groups = ws.groups;
	if (groups.size() < junctions.size())
		groups.resize(junctions.size());
	for (size_t i = 0; i < junctions.size(); i++)
		groups[i].clear();
	for (size_t i = 0; i < junctions.size(); i++)
		groups[find(static_cast<int>(i))].push_back(junctions[i]);

	// Point reached after `dist` metres along a chain (or its end).
	auto along = [&](int n, int e, double dist)
	{
		int cur = n, ce = e;
		double acc = 0;
		for (size_t guard = 0; guard <= g.edges.size(); guard++)
		{
			const int nx = g.other(ce, cur);
			acc += g.edges[ce].length;
			if (acc >= dist || g.degree(nx) != 2)
				return g.nodes[nx].p;
			int next = -1;
			for (int e2 : g.adj(nx))
				if (g.edges[e2].alive && e2 != ce)
					next = e2;
			cur = nx;
			ce = next;
		}
		return g.nodes[cur].p;
	};
	for (size_t k = 0; k < junctions.size(); k++)
	{
		const auto& grp = groups[k];
		if (grp.empty())
			continue;
		TLocalMeetPoint mp;
		int best = grp[0];
		for (int n : grp)
			if (g.nodes[n].clearance > g.nodes[best].clearance)
				best = n;
		mp.position = g.nodes[best].p;
		mp.clearance = g.nodes[best].clearance;
		const int gid = find(group[grp[0]]);
		for (int n : grp)
			for (int e : g.adj(n))
			{
				if (!g.edges[e].alive)
					continue;
				double len;
				int end;
				chainFrom(n, e, len, end, nullptr);
				if (group[end] >= 0 && find(group[end]) == gid &&
				    len < o.merge_distance)
					continue;  // internal to the merged meet-point
				const bool open = g.nodes[end].open;  // leads out of sight
				const TPoint2D q = along(n, e, o.exit_direction_length);
				const double b =
				    std::atan2(q.y - mp.position.y, q.x - mp.position.x);
				bool dup = false;
				for (double b2 : mp.exitBearings)
					if (std::abs(std::remainder(b - b2, 2 * M_PI)) < 0.35)
						dup = true;
				if (dup)
					continue;
				mp.exitBearings.push_back(b);
				mp.exitOpen.push_back(open);
			}
		if (mp.degree() < 3)
			continue;
		std::vector<int> inCluster;
		for (int n : grp)
		{
			size_t k = 0;
			while (k < mp.vertices.size() &&
			       (g.nodes[n].p - mp.vertices[k]).norm() >= kSameVertex)
				k++;
			if (k == mp.vertices.size())
			{
				mp.vertices.push_back(g.nodes[n].p);
				inCluster.push_back(1);
			}
			else
				mp.vertices[k] =
				    mp.vertices[k] +
				    (g.nodes[n].p - mp.vertices[k]) * (1.0 / ++inCluster[k]);
		}
		out.meetPoints.push_back(mp);
	}
	for (size_t n = 0; n < g.nodes.size(); n++)
		if (g.degree(static_cast<int>(n)) == 1 && !g.nodes[n].open &&
		    g.nodes[n].clearance >= o.dead_end_clearance)
		{
			int e = -1;
			for (int e2 : g.adj(static_cast<int>(n)))
				if (g.edges[e2].alive)
					e = e2;
			double len;
			int end;
			chainFrom(static_cast<int>(n), e, len, end, nullptr);
			// A short fragment on its own whose end was made by a cut (a run
			// of one or two samples between cuts) is no corridor end; a
			// Voronoi vertex is, even with the rest of the corridor out of
			// view (the robot on a dead end, facing its wall).
			if (g.nodes[n].leaf && g.degree(end) == 1 && len < o.spur_length)
				continue;
			const bool open = g.nodes[end].open;
			const TPoint2D q =
			    along(static_cast<int>(n), e, o.exit_direction_length);
			TLocalMeetPoint de;
			de.position = g.nodes[n].p;
			de.clearance = g.nodes[n].clearance;
			de.exitBearings.push_back(
			    std::atan2(q.y - de.position.y, q.x - de.position.x));
			de.exitOpen.push_back(open);
			out.deadEnds.push_back(de);
		}
	out.edges.reserve(std::count_if(
	    g.edges.begin(), g.edges.end(),
	    [](const TGraph::TEdge& e) { return e.alive; }));
	for (const auto& e : g.edges)
		if (e.alive)
			out.edges.emplace_back(g.nodes[e.a].p, g.nodes[e.b].p);
	return out;
}

int exitJunction(
    const TPoint2D& centre, double bearing, double radius, const TPoint2D& a,
    const TPoint2D& b, double& fromIt)
{
	const TPoint2D e =
	    centre +
	    TPoint2D(radius * std::cos(bearing), radius * std::sin(bearing));
	const int side = (e - a).norm() <= (e - b).norm() ? 0 : 1;
	const TPoint2D& o = side == 0 ? a : b;
	fromIt = std::atan2(e.y - o.y, e.x - o.x);
	return side;
}

bool isOffsetPair(const TLocalMeetPoint& mp, double minSeparation)
{
	return minSeparation > 0 && mp.vertices.size() == 2 &&
	       (mp.vertices[0] - mp.vertices[1]).norm() >= minSeparation;
}

std::array<TLocalMeetPoint, 2> splitOffsetPair(const TLocalMeetPoint& mp)
{
	const auto& v = mp.vertices;
	ASSERT_(v.size() == 2);
	std::array<TLocalMeetPoint, 2> half;
	for (int k = 0; k < 2; k++)
	{
		half[k].position = v[k];
		half[k].clearance = mp.clearance;
		half[k].vertices = {v[k]};
	}
	for (size_t k = 0; k < mp.exitBearings.size(); k++)
	{
		double b;
		const int h =
		    exitJunction(mp.position, mp.exitBearings[k], 1.0, v[0], v[1], b);
		half[h].exitBearings.push_back(b);
		half[h].exitOpen.push_back(mp.exitOpen[k]);
	}
	for (int k = 0; k < 2; k++)
	{
		const TPoint2D o = v[1 - k];
		half[k].exitBearings.push_back(std::atan2(o.y - v[k].y, o.x - v[k].x));
		half[k].exitOpen.push_back(false);
	}
	return half;
}

}  // namespace gvgmap::gvg
