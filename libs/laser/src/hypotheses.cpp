#include <gvgmap/laser/events.h>
#include <gvgmap/laser/hypotheses.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/exceptions.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace gvgmap::laser
{
using P2 = mrpt::math::TPoint2D;

void THypothesisOptions::loadFromConfigFile(
    const mrpt::config::CConfigFileBase& c, const std::string& s)
{
	MRPT_LOAD_CONFIG_VAR(lookahead_m, double, c, s);
	MRPT_LOAD_CONFIG_VAR(wall_line_dist_tol, double, c, s);
	MRPT_LOAD_HERE_CONFIG_VAR_DEGREES(
	    wall_angle_tol_deg, double, wall_angle_tol, c, s);
	MRPT_LOAD_HERE_CONFIG_VAR_DEGREES(
	    front_wall_angle_tol_deg, double, front_wall_angle_tol, c, s);
	MRPT_LOAD_CONFIG_VAR(front_wall_min_overlap, double, c, s);
	MRPT_LOAD_CONFIG_VAR(front_wall_join_tol_m, double, c, s);
	MRPT_LOAD_CONFIG_VAR(min_opening_m, double, c, s);
	MRPT_LOAD_CONFIG_VAR(crossing_min_overlap, double, c, s);
	MRPT_LOAD_CONFIG_VAR(open_space_width_m, double, c, s);
	MRPT_LOAD_CONFIG_VAR(obstacle_margin_m, double, c, s);
	MRPT_LOAD_CONFIG_VAR(obstacle_cluster_dist_m, double, c, s);
	MRPT_LOAD_CONFIG_VAR(robot_width_m, double, c, s);
	MRPT_LOAD_CONFIG_VAR(safety_margin_m, double, c, s);
	MRPT_LOAD_HERE_CONFIG_VAR_DEGREES(
	    occlusion_bearing_tol_deg, double, occlusion_bearing_tol, c, s);

	ASSERT_GT_(lookahead_m, 0.0);
	ASSERT_GT_(wall_line_dist_tol, 0.0);
	ASSERT_GT_(wall_angle_tol, 0.0);
	ASSERT_LT_(wall_angle_tol, M_PI / 2);
	ASSERT_GT_(front_wall_angle_tol, 0.0);
	ASSERT_LT_(front_wall_angle_tol, M_PI / 2);
	ASSERT_GT_(front_wall_min_overlap, 0.0);
	ASSERT_LE_(front_wall_min_overlap, 1.0);
	ASSERT_GE_(front_wall_join_tol_m, 0.0);
	ASSERT_GT_(min_opening_m, 0.0);
	ASSERT_GT_(crossing_min_overlap, 0.0);
	ASSERT_LE_(crossing_min_overlap, 1.0);
	ASSERT_GT_(open_space_width_m, 0.0);
	ASSERT_GE_(obstacle_margin_m, 0.0);
	ASSERT_GE_(obstacle_cluster_dist_m, 0.0);
	ASSERT_GT_(robot_width_m, 0.0);
	ASSERT_GE_(safety_margin_m, 0.0);
	ASSERT_GE_(occlusion_bearing_tol, 0.0);
}

void THypothesisOptions::saveToConfigFile(
    mrpt::config::CConfigFileBase& c, const std::string& s) const
{
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    lookahead_m, "Segments and events considered up to [m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    wall_line_dist_tol, "Collinearity with the walls: distance [m]");
	MRPT_SAVE_CONFIG_VAR_DEGREES_COMMENT(
	    "wall_angle_tol_deg", wall_angle_tol,
	    "Collinearity with the walls: angle [deg]");
	MRPT_SAVE_CONFIG_VAR_DEGREES_COMMENT(
	    "front_wall_angle_tol_deg", front_wall_angle_tol,
	    "Max angle front wall / corridor normal [deg]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    front_wall_min_overlap,
	    "Min fraction of the corridor width a front wall covers [1]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    front_wall_join_tol_m, "A front wall reaches a wall line within [m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    min_opening_m, "Min wall end / front wall distance for an opening [m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    crossing_min_overlap,
	    "Min overlap of facing gaps for a crossing, of the smaller gap [1]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    open_space_width_m, "Corridors wider than this are open spaces [m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    obstacle_margin_m, "Obstacles are this far inside the walls [m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    obstacle_cluster_dist_m,
	    "Obstacle pieces closer form one obstacle [m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(robot_width_m, "Robot width [m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    safety_margin_m, "Clearance wanted on each side of the robot [m]");
	MRPT_SAVE_CONFIG_VAR_DEGREES_COMMENT(
	    "occlusion_bearing_tol_deg", occlusion_bearing_tol,
	    "Bearing tolerance of the occlusion test [deg]");
}

double TGvgObstacle::distance(const P2& p, P2* grad) const
{
	P2 closest = a;
	switch (kind)
	{
		case Kind::Line:
		{
			if (grad)
				*grad = normal;
			return normal.x * (p.x - a.x) + normal.y * (p.y - a.y);
		}
		case Kind::Point:
			break;
		case Kind::Segment:
		{
			const P2 d = b - a;
			const double L2 = d.sqrNorm();
			double u =
			    L2 > 0 ? ((p.x - a.x) * d.x + (p.y - a.y) * d.y) / L2 : 0;
			u = std::clamp(u, 0.0, 1.0);
			closest = a + d * u;
			break;
		}
	}
	const P2 v = p - closest;
	const double n = v.norm();
	if (grad)
		*grad = n > 1e-12 ? v * (1.0 / n) : P2(0, 0);
	return n;
}

bool equidistantPoint(
    const std::vector<TGvgObstacle>& obstacles, const P2& guess, P2& result)
{
	result = guess;
	const size_t N = obstacles.size();
	if (N < 3)
		return false;
	P2 p = guess;
	double maxRes = 0, gradNorm = 0;
	for (int it = 0; it < 100; it++)
	{
		P2 g0;
		const double d0 = obstacles[0].distance(p, &g0);
		// Normal equations of r_i = d_i - d_0, J_i = g_i - g_0.
		double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
		maxRes = 0;
		for (size_t i = 1; i < N; i++)
		{
			P2 gi;
			const double r = obstacles[i].distance(p, &gi) - d0;
			const double jx = gi.x - g0.x, jy = gi.y - g0.y;
			a11 += jx * jx;
			a12 += jx * jy;
			a22 += jy * jy;
			b1 -= jx * r;
			b2 -= jy * r;
			maxRes = std::max(maxRes, std::abs(r));
		}
		gradNorm = std::hypot(b1, b2);
		const double lambda = 1e-9;
		a11 += lambda;
		a22 += lambda;
		const double det = a11 * a22 - a12 * a12;
		if (std::abs(det) < 1e-18)
			break;
		double dx = (a22 * b1 - a12 * b2) / det;
		double dy = (a11 * b2 - a12 * b1) / det;
		const double step = std::hypot(dx, dy);
		if (step > 1.0)
		{
			dx /= step;
			dy /= step;
		}
		p.x += dx;
		p.y += dy;
		if (step < 1e-10)
			break;
	}
	result = p;
	return N == 3 ? maxRes < 1e-4 : gradNorm < 1e-6;
}

namespace
{
/** A segment in corridor coordinates (x = s along, y = t lateral). */
struct TCSeg
{
	P2 a, b;
	size_t seg = 0;
	double sMin() const { return std::min(a.x, b.x); }
	double sMax() const { return std::max(a.x, b.x); }
	double tMin() const { return std::min(a.y, b.y); }
	double tMax() const { return std::max(a.y, b.y); }
	/** |cos| of the angle to the corridor direction. */
	double alongCos() const
	{
		const double L = (b - a).norm();
		return L > 0 ? std::abs(b.x - a.x) / L : 0;
	}
	/** s of the (infinite) line at lateral t. */
	double alongAt(double t) const
	{
		if (std::abs(b.y - a.y) < 1e-9)
			return 0.5 * (a.x + b.x);
		return a.x + (t - a.y) * (b.x - a.x) / (b.y - a.y);
	}
};

double segSegDistance(const TCSeg& x, const TCSeg& y)
{
	const auto sx = TGvgObstacle::segment(x.a, x.b);
	const auto sy = TGvgObstacle::segment(y.a, y.b);
	return std::min(
	    {sx.distance(y.a, nullptr), sx.distance(y.b, nullptr),
	     sy.distance(x.a, nullptr), sy.distance(x.b, nullptr)});
}

/** Clips [a,b] to lo <= coordinate(k) <= hi: parameter range [l0, l1]. */
bool clipParam(
    double va, double vb, double lo, double hi, double& l0, double& l1)
{
	if (std::abs(vb - va) < 1e-12)
		return va >= lo && va <= hi && l0 <= l1;
	double u0 = (lo - va) / (vb - va), u1 = (hi - va) / (vb - va);
	if (u0 > u1)
		std::swap(u0, u1);
	l0 = std::max(l0, u0);
	l1 = std::min(l1, u1);
	return l0 <= l1;
}

struct TCluster
{
	std::vector<TCSeg> pieces;  //!< clipped to the corridor interior
	double sMin = 0, tMin = 0, tMax = 0;
	double bMin = 0, bMax = 0;  //!< bearing span (robot frame) [rad]
};

struct TCoverage
{
	std::vector<std::pair<double, double>> iv;  //!< sorted along ranges
	double reach = -std::numeric_limits<double>::infinity();
	bool seen() const { return !iv.empty(); }
	/** [a, b] covered except holes <= hole. */
	bool covers(double a, double b, double hole) const
	{
		double cursor = a;
		for (const auto& [x, y] : iv)
		{
			if (y < cursor)
				continue;
			if (x > cursor + hole)
				return false;
			cursor = std::max(cursor, y);
			if (cursor >= b)
				return true;
		}
		return cursor >= b - hole;
	}
};

double bearing(const P2& p)
{
	return std::atan2(p.y, p.x);
}

}  // namespace

std::vector<TMeetPointHypothesis> generateHypotheses(
    const std::vector<TLineSegment>& segs, const TCorridorEstimate& c,
    const std::vector<TWallEvent>& events, const THypothesisOptions& opt)
{
	std::vector<TMeetPointHypothesis> out;
	if (!c.valid || c.width <= 0)
		return out;
	const TCorridorFrame F(c);
	const double hw = 0.5 * c.width, w = c.width;
	const double L = opt.lookahead_m;
	auto toC = [&](const P2& p) { return P2(F.along(p), F.lateral(p)); };

	// --- 1. walls, front wall, obstacles, outside segments -----------------
	std::vector<bool> isWall(segs.size(), false);
	TCoverage cov[2];  // [0]: left, [1]: right
	for (const int side : {+1, -1})
	{
		auto& cv = cov[side > 0 ? 0 : 1];
		for (const size_t i : collinearWallSegments(
		         segs, c, side, opt.wall_line_dist_tol, opt.wall_angle_tol))
		{
			isWall[i] = true;
			const double s0 = F.along(segs[i].p0), s1 = F.along(segs[i].p1);
			const double a = std::min(s0, s1), b = std::max(s0, s1);
			if (a > L)
				continue;
			cv.iv.emplace_back(a, b);
			cv.reach = std::max(cv.reach, b);
		}
		std::sort(cv.iv.begin(), cv.iv.end());
	}
	auto coverage = [&](int side) -> const TCoverage&
	{ return cov[side > 0 ? 0 : 1]; };

	const double sinFront = std::sin(opt.front_wall_angle_tol);
	const double cosWall = std::cos(opt.wall_angle_tol);
	bool haveFront = false;
	TCSeg front;
	double frontS = std::numeric_limits<double>::infinity();
	std::vector<TCSeg> rest;
	for (size_t i = 0; i < segs.size(); i++)
	{
		if (isWall[i])
			continue;
		TCSeg cs{toC(segs[i].p0), toC(segs[i].p1), i};
		if (cs.sMax() <= 0 || cs.sMin() > L)
			continue;
		const double tLo = std::max(cs.tMin(), -hw),
		             tHi = std::min(cs.tMax(), hw);
		const bool perpendicular = cs.alongCos() <= sinFront;
		const bool covering = tHi - tLo >= opt.front_wall_min_overlap * w;
		const bool joins = cs.tMax() >= hw - opt.front_wall_join_tol_m ||
		                   cs.tMin() <= -hw + opt.front_wall_join_tol_m;
		if (perpendicular && covering && joins)
		{
			const double sMid = cs.alongAt(0.5 * (tLo + tHi));
			if (sMid > 0 && sMid <= L && sMid < frontS)
			{
				if (haveFront)
					rest.push_back(front);
				front = cs;
				frontS = sMid;
				haveFront = true;
				continue;
			}
		}
		rest.push_back(cs);
	}
	// Nearest s of the front wall inside the corridor.
	double frontMinS = std::numeric_limits<double>::infinity();
	if (haveFront)
		frontMinS = std::min(front.alongAt(hw), front.alongAt(-hw));
	auto frontAt = [&](int side) { return front.alongAt(side * hw); };

	std::vector<TCSeg> pieces, outside;
	for (const auto& cs : rest)
	{
		double l0 = 0, l1 = 1;
		const double lim = hw - opt.obstacle_margin_m;
		bool inside =
		    clipParam(cs.a.y, cs.b.y, -lim, lim, l0, l1) &&
		    clipParam(cs.a.x, cs.b.x, 1e-6, std::min(L, frontMinS), l0, l1);
		if (inside)
		{
			const P2 d = cs.b - cs.a;
			pieces.push_back({cs.a + d * l0, cs.a + d * l1, cs.seg});
		}
		else
			outside.push_back(cs);
	}

	// Cluster the obstacle pieces (union-find).
	std::vector<size_t> parent(pieces.size());
	std::iota(parent.begin(), parent.end(), 0);
	auto root = [&](size_t i)
	{
		while (parent[i] != i)
			i = parent[i] = parent[parent[i]];
		return i;
	};
	for (size_t i = 0; i < pieces.size(); i++)
		for (size_t j = i + 1; j < pieces.size(); j++)
			if (segSegDistance(pieces[i], pieces[j]) <=
			    opt.obstacle_cluster_dist_m)
				parent[root(i)] = root(j);
	std::vector<TCluster> clusters;
	std::vector<int> clusterOf(pieces.size(), -1);
	for (size_t i = 0; i < pieces.size(); i++)
	{
		const size_t r = root(i);
		if (clusterOf[r] < 0)
		{
			clusterOf[r] = static_cast<int>(clusters.size());
			clusters.emplace_back();
			auto& k = clusters.back();
			k.sMin = k.bMin = std::numeric_limits<double>::infinity();
			k.tMin = std::numeric_limits<double>::infinity();
			k.tMax = k.bMax = -std::numeric_limits<double>::infinity();
		}
		auto& k = clusters[clusterOf[r]];
		const auto& pc = pieces[i];
		k.pieces.push_back(pc);
		k.sMin = std::min(k.sMin, pc.sMin());
		k.tMin = std::min(k.tMin, std::max(-hw, pc.tMin()));
		k.tMax = std::max(k.tMax, std::min(hw, pc.tMax()));
		for (const auto& q : {segs[pc.seg].p0, segs[pc.seg].p1})
		{
			k.bMin = std::min(k.bMin, bearing(q));
			k.bMax = std::max(k.bMax, bearing(q));
		}
	}

	// --- 2. events: ahead, before the front wall, not occlusions ------------
	auto occluded = [&](const P2& p, double along)
	{
		for (const auto& k : clusters)
		{
			const double b = bearing(p);
			if (k.sMin < along && b >= k.bMin - opt.occlusion_bearing_tol &&
			    b <= k.bMax + opt.occlusion_bearing_tol)
				return true;
		}
		return false;
	};
	std::vector<TWallEvent> discL, discR;
	const TWallEvent* endL = nullptr;
	const TWallEvent* endR = nullptr;
	for (const auto& ev : events)
	{
		if (ev.along <= 0 || ev.along > L)
			continue;
		if (haveFront &&
		    ev.along > frontAt(ev.side) + 2 * opt.wall_line_dist_tol)
			continue;
		if (ev.kind == TWallEventKind::Discontinuity)
		{
			if (occluded(ev.position, ev.along) &&
			    occluded(ev.resume, F.along(ev.resume)))
				continue;
			(ev.side > 0 ? discL : discR).push_back(ev);
		}
		else
		{
			if (occluded(ev.position, ev.along))
				continue;
			(ev.side > 0 ? endL : endR) = &ev;
		}
	}

	// --- 3. hypotheses -------------------------------------------------------
	auto emit = [&](TMeetPointType type, const P2& pc, int seen, int items)
	{
		TMeetPointHypothesis h;
		h.type = type;
		h.position = F.toRobot(pc.x, pc.y);
		h.distance = h.position.norm();
		h.confidence =
		    std::min(1.0, 0.2 + 0.8 * seen / static_cast<double>(items));
		out.push_back(h);
	};
	auto wallLine = [&](int side) {
		return TGvgObstacle::line({0, side * hw}, {0, -1.0 * side});
	};
	auto frontLine = [&]()
	{
		const P2 d = (front.b - front.a) * (1.0 / (front.b - front.a).norm());
		P2 nrm(-d.y, d.x);
		const P2 robot(0, c.offset);
		if (nrm.x * (robot.x - front.a.x) + nrm.y * (robot.y - front.a.y) < 0)
			nrm = nrm * -1.0;
		return TGvgObstacle::line(front.a, nrm);
	};
	auto solve = [&](const std::vector<TGvgObstacle>& obs, const P2& guess)
	{
		P2 r;
		if (!equidistantPoint(obs, guess, r))
			return guess;
		return r;
	};
	// The far wall of a branch on `side` seen through the opening: a
	// perpendicular segment outside the corridor with its along in [sNear,
	// sFar]. Returns the nearest such along, or NaN.
	auto branchWall = [&](int side, double sNear, double sFar)
	{
		double best = std::numeric_limits<double>::quiet_NaN();
		for (const auto& cs : outside)
		{
			if (cs.alongCos() > sinFront)
				continue;
			if (side * cs.a.y < hw - opt.front_wall_join_tol_m ||
			    side * cs.b.y < hw - opt.front_wall_join_tol_m)
				continue;
			const double s = 0.5 * (cs.a.x + cs.b.x);
			if (s < sNear || s > sFar)
				continue;
			if (std::isnan(best) || s < best)
				best = s;
		}
		return best;
	};
	const double near = 2 * opt.wall_line_dist_tol;

	// Crossings, then T junctions from the remaining discontinuities.
	std::vector<bool> usedR(discR.size(), false);
	for (const auto& l : discL)
	{
		const double aL = l.along, bL = F.along(l.resume);
		bool crossing = false;
		for (size_t j = 0; j < discR.size() && !crossing; j++)
		{
			if (usedR[j])
				continue;
			const auto& r = discR[j];
			const double aR = r.along, bR = F.along(r.resume);
			const double overlap = std::min(bL, bR) - std::max(aL, aR);
			const double minGap = std::min(bL - aL, bR - aR);
			if (overlap < opt.crossing_min_overlap * minGap)
				continue;
			usedR[j] = crossing = true;
			const std::vector<TGvgObstacle> obs = {
			    TGvgObstacle::point(toC(l.position)),
			    TGvgObstacle::point(toC(l.resume)),
			    TGvgObstacle::point(toC(r.position)),
			    TGvgObstacle::point(toC(r.resume))};
			const P2 guess(0.25 * (aL + bL + aR + bR), 0);
			int seen = 4;  // the four corners
			seen += overlap >= 0.8 * minGap;
			seen += !std::isnan(branchWall(+1, bL - near, bL + near));
			seen += !std::isnan(branchWall(-1, bR - near, bR + near));
			emit(TMeetPointType::Crossing, solve(obs, guess), seen, 7);
		}
		if (!crossing)
		{
			const double s0 = aL, s1 = bL;
			const std::vector<TGvgObstacle> obs = {
			    wallLine(-1), TGvgObstacle::point(toC(l.position)),
			    TGvgObstacle::point(toC(l.resume))};
			int seen = 2;
			seen += coverage(-1).covers(s0, s1, opt.min_opening_m);
			seen += !std::isnan(branchWall(+1, s1 - near, s1 + near));
			emit(
			    TMeetPointType::TJunctionLeft,
			    solve(obs, P2(0.5 * (s0 + s1), 0)), seen, 4);
		}
	}
	for (size_t j = 0; j < discR.size(); j++)
	{
		if (usedR[j])
			continue;
		const auto& r = discR[j];
		const double s0 = r.along, s1 = F.along(r.resume);
		const std::vector<TGvgObstacle> obs = {
		    wallLine(+1), TGvgObstacle::point(toC(r.position)),
		    TGvgObstacle::point(toC(r.resume))};
		int seen = 2;
		seen += coverage(+1).covers(s0, s1, opt.min_opening_m);
		seen += !std::isnan(branchWall(-1, s1 - near, s1 + near));
		emit(
		    TMeetPointType::TJunctionRight, solve(obs, P2(0.5 * (s0 + s1), 0)),
		    seen, 4);
	}

	const TWallEvent* ends[2] = {endL, endR};
	auto endOf = [&](int side) { return ends[side > 0 ? 0 : 1]; };
	if (haveFront)
	{
		bool open[2] = {false, false};
		P2 corner[2];
		int seen = 1, items = 1;  // the front wall
		for (const int side : {+1, -1})
		{
			const int k = side > 0 ? 0 : 1;
			const double f = frontAt(side);
			if (const auto* e = endOf(side); e)
			{
				open[k] = f - e->along >= opt.min_opening_m;
				corner[k] = toC(e->position);
			}
			else if (coverage(side).seen())
			{
				open[k] = f - coverage(side).reach >= opt.min_opening_m;
				corner[k] = P2(coverage(side).reach, side * hw);
			}
			items += 2;
			if (open[k])
			{
				seen += endOf(side) != nullptr;
				seen += side * (side > 0 ? front.tMax() : front.tMin()) >=
				        hw + near;
			}
			else
			{
				seen += coverage(side).seen() &&
				        coverage(side).reach >= f - opt.min_opening_m;
				seen += side * (side > 0 ? front.tMax() : front.tMin()) >=
				        hw - opt.front_wall_join_tol_m;
			}
		}
		const double fMid = front.alongAt(0);
		if (open[0] && open[1])
		{
			const std::vector<TGvgObstacle> obs = {
			    frontLine(), TGvgObstacle::point(corner[0]),
			    TGvgObstacle::point(corner[1])};
			const P2 guess(0.5 * (0.5 * (corner[0].x + corner[1].x) + fMid), 0);
			emit(TMeetPointType::TJunctionEnd, solve(obs, guess), seen, items);
		}
		else if (open[0] || open[1])
		{
			const int side = open[0] ? +1 : -1;
			const P2& cn = corner[open[0] ? 0 : 1];
			const std::vector<TGvgObstacle> obs = {
			    wallLine(-side), frontLine(), TGvgObstacle::point(cn)};
			const P2 guess(0.5 * (cn.x + frontAt(side)), 0);
			emit(
			    side > 0 ? TMeetPointType::TurnLeft : TMeetPointType::TurnRight,
			    solve(obs, guess), seen, items);
		}
		else
		{
			const std::vector<TGvgObstacle> obs = {
			    wallLine(+1), wallLine(-1), frontLine()};
			emit(
			    TMeetPointType::DeadEnd, solve(obs, P2(fMid - hw, 0)), seen,
			    items);
		}
	}
	else if (endL && endR)
	{
		const P2 cl = toC(endL->position), cr = toC(endR->position);
		bool nothingAhead = true;
		const double sMouth = std::max(cl.x, cr.x);
		for (const auto& cs : outside)
			if (cs.sMax() > sMouth && cs.sMin() <= L)
				nothingAhead = false;
		emit(TMeetPointType::OpenSpace, (cl + cr) * 0.5, 2 + nothingAhead, 3);
	}
	else if (endL || endR)
	{
		const int side = endL ? +1 : -1;
		const TWallEvent& e = endL ? *endL : *endR;
		const P2 c0 = toC(e.position);
		// Widening: a wall parallel to the corridor, farther out on that side.
		bool widening = false;
		for (const auto& cs : outside)
			if (cs.alongCos() >= cosWall && cs.sMax() > e.along &&
			    side * 0.5 * (cs.a.y + cs.b.y) + hw >= opt.open_space_width_m)
				widening = true;
		const bool oppositeGoesOn =
		    coverage(-side).reach > e.along + opt.min_opening_m;
		if (widening)
		{
			emit(TMeetPointType::OpenSpace, P2(c0.x, 0), 2 + oppositeGoesOn, 3);
		}
		else
		{
			const double sb = branchWall(
			    side, e.along + opt.min_opening_m,
			    e.along + opt.open_space_width_m);
			const double gap = std::isnan(sb) ? w : sb - e.along;
			const std::vector<TGvgObstacle> obs = {
			    wallLine(-side), TGvgObstacle::point(c0),
			    TGvgObstacle::point(P2(e.along + gap, side * hw))};
			const int seen = 1 + !std::isnan(sb) +
			                 coverage(-side).covers(
			                     e.along, e.along + gap, opt.min_opening_m);
			emit(
			    side > 0 ? TMeetPointType::TJunctionLeft
			             : TMeetPointType::TJunctionRight,
			    solve(obs, P2(e.along + 0.5 * gap, 0)), seen, 3);
		}
	}

	// Obstacles inside the corridor (figure 1 (e), (f)).
	const double needed = opt.robot_width_m + 2 * opt.safety_margin_m;
	for (const auto& k : clusters)
	{
		const double gapLeft = hw - k.tMax, gapRight = k.tMin + hw;
		const bool avoidable = std::max(gapLeft, gapRight) >= needed;
		const P2 guess(k.sMin - hw, 0);
		const TCSeg* nearest = &k.pieces.front();
		double dmin = std::numeric_limits<double>::infinity();
		for (const auto& pc : k.pieces)
		{
			const double d =
			    TGvgObstacle::segment(pc.a, pc.b).distance(guess, nullptr);
			if (d < dmin)
			{
				dmin = d;
				nearest = &pc;
			}
		}
		const std::vector<TGvgObstacle> obs = {
		    wallLine(+1), wallLine(-1),
		    TGvgObstacle::segment(nearest->a, nearest->b)};
		const double s0 = std::max(0.0, k.sMin - 0.5);
		int seen = 0;
		seen += coverage(+1).covers(s0, k.sMin, opt.min_opening_m);
		seen += coverage(-1).covers(s0, k.sMin, opt.min_opening_m);
		seen += k.tMax < hw - opt.obstacle_margin_m &&
		        k.tMin > -hw + opt.obstacle_margin_m;
		emit(
		    avoidable ? TMeetPointType::ObstacleAvoidable
		              : TMeetPointType::ObstacleBlocking,
		    solve(obs, guess), seen, 3);
	}

	if (out.empty())
	{
		double s = L;
		int nSeen = 0;
		for (const int side : {+1, -1})
			if (coverage(side).seen())
			{
				s = std::min(s, coverage(side).reach);
				nSeen++;
			}
		s = std::max(0.0, s);
		TMeetPointHypothesis h;
		h.type = TMeetPointType::Straight;
		h.position = F.toRobot(s, 0);
		h.distance = h.position.norm();
		h.confidence = nSeen ? 0.2 + 0.8 * std::min(1.0, s / L) : 0.2;
		out.push_back(h);
	}

	std::sort(
	    out.begin(), out.end(),
	    [](const TMeetPointHypothesis& x, const TMeetPointHypothesis& y)
	    { return x.distance < y.distance; });
	return out;
}

}  // namespace gvgmap::laser
