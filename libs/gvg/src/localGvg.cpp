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

// Is p (robot frame) in the free space seen by the scan?
struct TVisibility
{
	const laser::TFilteredScan& scan;
	double margin, maxRange;
	bool operator()(const TPoint2D& p) const
	{
		const double dx = p.x - scan.sensorX, dy = p.y - scan.sensorY;
		const double r = std::sqrt(dx * dx + dy * dy);
		if (r > maxRange)
			return false;
		if (r < 0.05)
			return true;
		return r < scan.freeRangeAt(std::atan2(dy, dx)) - margin;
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
	std::vector<TNode> nodes;
	std::vector<TEdge> edges;
	std::vector<std::vector<int>> adj;  // node -> edge ids

	int addNode(const TNode& n)
	{
		nodes.push_back(n);
		adj.emplace_back();
		return static_cast<int>(nodes.size()) - 1;
	}
	void addEdge(int a, int b)
	{
		if (a == b)
			return;
		edges.push_back({a, b, (nodes[a].p - nodes[b].p).norm()});
		adj[a].push_back(static_cast<int>(edges.size()) - 1);
		adj[b].push_back(static_cast<int>(edges.size()) - 1);
	}
	int degree(int n) const
	{
		int d = 0;
		for (int e : adj[n])
			d += edges[e].alive ? 1 : 0;
		return d;
	}
	int other(int e, int n) const
	{
		return edges[e].a == n ? edges[e].b : edges[e].a;
	}
};
}  // namespace

TLocalGvg computeLocalGvg(
    const laser::TFilteredScan& scan, const laser::TSegmentation& seg,
    const TLocalGvgOptions& o)
{
	TLocalGvg out;
	const TPoint2D sensor(scan.sensorX, scan.sensorY);

	// 1. Sites, in integer mm, free of intersections (Boost's requirement).
	std::vector<ISegment> segs;
	std::vector<IPoint> points;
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
	for (size_t i = 0; i < segs.size(); i++)
		for (size_t j = i + 1; j < segs.size(); j++)
			if (badIntersection(segs[i], segs[j]))
			{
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
				i = static_cast<size_t>(-1);  // restart: indices moved
				break;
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
	// Points must not lie on segments nor repeat.
	std::sort(
	    points.begin(), points.end(),
	    [](const IPoint& a, const IPoint& b)
	    { return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y(); });
	points.erase(std::unique(points.begin(), points.end()), points.end());
	points.erase(
	    std::remove_if(
	        points.begin(), points.end(),
	        [&](const IPoint& p)
	        {
		        for (const auto& s : segs)
			        if (distancePointSegment(
			                toMetres(p), toMetres(s.low()),
			                toMetres(s.high())) < 0.005)
				        return true;
		        return false;
	        }),
	    points.end());
	out.numSites = points.size() + segs.size();
	if (out.numSites < 2)  // two walls already have a bisector
		return out;

	bp::voronoi_diagram<double> vd;
	bp::construct_voronoi(
	    points.begin(), points.end(), segs.begin(), segs.end(), &vd);

	// Distance from q to the site of a cell.
	auto sitePoint = [&](const bp::voronoi_cell<double>& c) -> IPoint
	{
		const size_t i = c.source_index();
		if (c.source_category() == bp::SOURCE_CATEGORY_SINGLE_POINT)
			return points[i];
		const auto& s = segs[i - points.size()];
		return c.source_category() == bp::SOURCE_CATEGORY_SEGMENT_START_POINT
		           ? s.low()
		           : s.high();
	};
	auto siteDistance =
	    [&](const bp::voronoi_cell<double>& c, const TPoint2D& q)
	{
		if (c.contains_point())
		{
			const TPoint2D d = q - toMetres(sitePoint(c));
			return std::sqrt(d.x * d.x + d.y * d.y);
		}
		const auto& s = segs[c.source_index() - points.size()];
		return distancePointSegment(q, toMetres(s.low()), toMetres(s.high()));
	};
	const TVisibility visible{scan, o.visibility_margin, o.max_range};

	// 2. Graph of the kept GVG: accepted vertices + cut leaves.
	TGraph g;
	std::vector<int> vertexNode(vd.num_vertices(), -1);
	std::vector<double> vertexClearance(vd.num_vertices(), 0);
	{
		size_t k = 0;
		for (auto it = vd.vertices().begin(); it != vd.vertices().end();
		     ++it, ++k)
		{
			it->color(k);
			const TPoint2D p = toMetres(it->x(), it->y());
			const double c = siteDistance(*it->incident_edge()->cell(), p);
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
		const double L = cu.approxLength(s0, s1);
		const int steps = std::max(1, static_cast<int>(std::ceil(L / kStep)));
		int runStart = -1;  // node at the start of the current run
		TPoint2D lastP = cu.at(s0);
		double lastC = 0;
		bool prevVisibilityFail = false;
		for (int i = 0; i <= steps; i++)
		{
			const TPoint2D q = cu.at(s0 + (s1 - s0) * double(i) / steps);
			const double c = std::min(
			    siteDistance(*e.cell(), q), siteDistance(*e.twin()->cell(), q));
			// Visibility only matters where the clearance is enough.
			const bool vis = c >= o.min_clearance && visible(q);
			const bool firstFails = i == 0 && !(n0 >= 0 || vis);
			if (singleRun && firstFails)
				return;
			const bool ok = (i == 0 && n0 >= 0) || (i == steps && n1 >= 0) ||
			                (vis && c >= o.min_clearance);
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
				const auto& s = segs[sc.source_index() - points.size()];
				cu.setParabola(
				    toMetres(sitePoint(pc)), toMetres(s.low()),
				    toMetres(s.high()));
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
		const TPoint2D p1 = toMetres(sitePoint(*e.cell()));
		const TPoint2D p2 = toMetres(sitePoint(*e.twin()->cell()));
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

	// 3. Prune closed short spurs, repeatedly.
	auto chainFrom = [&](int n, int e, double& len, int& endNode)
	{
		// Follows degree-2 nodes from n through edge e; returns the edges.
		std::vector<int> chain;
		int cur = n, ce = e;
		len = 0;
		while (true)
		{
			chain.push_back(ce);
			len += g.edges[ce].length;
			const int nx = g.other(ce, cur);
			if (g.degree(nx) != 2 || chain.size() > g.edges.size())
			{
				endNode = nx;
				break;
			}
			int next = -1;
			for (int e2 : g.adj[nx])
				if (g.edges[e2].alive && e2 != ce)
					next = e2;
			cur = nx;
			ce = next;
		}
		return chain;
	};
	// A spur runs into a corner: its clearance falls quickly (a 90 deg corner
	// loses 1/sqrt(2) m of clearance per metre), unlike a real branch.
	for (int iter = 0; iter < 8; iter++)
	{
		std::vector<int> prune;
		for (size_t n = 0; n < g.nodes.size(); n++)
		{
			if (g.degree(static_cast<int>(n)) != 1 || g.nodes[n].open)
				continue;
			int e = -1;
			for (int e2 : g.adj[n])
				if (g.edges[e2].alive)
					e = e2;
			double len;
			int end;
			auto chain = chainFrom(static_cast<int>(n), e, len, end);
			if (g.degree(end) < 3)
				continue;
			const double drop = g.nodes[end].clearance - g.nodes[n].clearance;
			if (len < o.spur_length || len < o.spur_clearance_ratio * drop)
				prune.insert(prune.end(), chain.begin(), chain.end());
		}
		if (prune.empty())
			break;
		for (int c : prune)
			g.edges[c].alive = false;
	}

	// 4. Meet-points: degree >= 3, merged across short chains.
	std::vector<int> junctions;
	for (size_t n = 0; n < g.nodes.size(); n++)
		if (g.degree(static_cast<int>(n)) >= 3)
			junctions.push_back(static_cast<int>(n));
	std::vector<int> group(g.nodes.size(), -1);
	std::vector<int> parent(junctions.size());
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
		for (int e : g.adj[junctions[i]])
		{
			if (!g.edges[e].alive)
				continue;
			double len;
			int end;
			chainFrom(junctions[i], e, len, end);
			if (group[end] >= 0 && len < o.merge_distance)
				parent[find(static_cast<int>(i))] = find(group[end]);
		}
	std::vector<std::vector<int>> groups(junctions.size());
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
			for (int e2 : g.adj[nx])
				if (g.edges[e2].alive && e2 != ce)
					next = e2;
			cur = nx;
			ce = next;
		}
		return g.nodes[cur].p;
	};
	for (const auto& grp : groups)
	{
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
			for (int e : g.adj[n])
			{
				if (!g.edges[e].alive)
					continue;
				double len;
				int end;
				chainFrom(n, e, len, end);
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
		if (mp.degree() >= 3)
			out.meetPoints.push_back(mp);
	}
	for (size_t n = 0; n < g.nodes.size(); n++)
		if (g.degree(static_cast<int>(n)) == 1 && !g.nodes[n].open &&
		    g.nodes[n].clearance >= o.dead_end_clearance)
		{
			int e = -1;
			for (int e2 : g.adj[n])
				if (g.edges[e2].alive)
					e = e2;
			double len;
			int end;
			chainFrom(static_cast<int>(n), e, len, end);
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
	for (const auto& e : g.edges)
		if (e.alive)
			out.edges.emplace_back(g.nodes[e.a].p, g.nodes[e.b].p);
	return out;
}

}  // namespace gvgmap::gvg
