#include <gvgmap/gvg/explorationPlanning.h>
#include <gvgmap/gvg/seenJunctions.h>
#include <mrpt/core/bits_math.h>
#include <mrpt/core/exceptions.h>
#include <mrpt/math/wrap2pi.h>
#include <mrpt/poses/CPose2D.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace gvgmap::gvg
{
using mrpt::math::TPoint2D;
using mrpt::math::TPose2D;
using mrpt::math::wrapToPi;
using mrpt::poses::CPose2D;

void addSightings(
    std::vector<TJunctionSighting>& out, const TLocalGvg& gvg,
    const TPose2D& robot, double range, double time)
{
	const double c = std::cos(robot.phi), s = std::sin(robot.phi);
	auto add = [&](const TPoint2D& p, const std::vector<double>& branches,
	               double clearance)
	{
		if (p.norm() > range)
			return;
		TJunctionSighting v;
		v.at = {robot.x + c * p.x - s * p.y, robot.y + s * p.x + c * p.y};
		for (double b : branches)
			v.branches.push_back(wrapToPi(b + robot.phi));
		v.clearance = clearance;
		v.time = time;
		out.push_back(std::move(v));
	};
	for (const auto& mp : gvg.meetPoints)
	{
		if (mp.vertices.size() == 2)
			for (const auto& half : splitOffsetPair(mp))
				add(half.position, half.exitBearings, mp.clearance);
		else if (mp.vertices.size() == 1)
			add(mp.vertices[0], mp.exitBearings, mp.clearance);
		else  // merged from three or more: whose branch is whose is unknown
			for (const auto& q : mp.vertices)
				add(q, {}, mp.clearance);
	}
}

std::vector<TSightingGroup> groupSightings(
    const std::vector<TJunctionSighting>& sightings, double radius)
{
	ASSERT_GT_(radius, 0.0);
	struct TSum
	{
		TPoint2D sum{0, 0};
		std::vector<size_t> views;
		TPoint2D mean() const { return sum * (1.0 / views.size()); }
	};
	std::vector<TSum> groups;
	// Groups by the cell of their first member; a mean stays within a few
	// cells of it.
	std::unordered_map<int64_t, std::vector<size_t>> byCell;
	auto cell = [&](double v)
	{ return static_cast<int64_t>(std::floor(v / radius)); };
	auto key = [](int64_t i, int64_t j) { return i * 1000003 + j; };
	for (size_t i = 0; i < sightings.size(); i++)
	{
		const TPoint2D& p = sightings[i].at;
		const int64_t ci = cell(p.x), cj = cell(p.y);
		int best = -1;
		double bestD = radius;
		for (int64_t di = -2; di <= 2; di++)
			for (int64_t dj = -2; dj <= 2; dj++)
			{
				const auto it = byCell.find(key(ci + di, cj + dj));
				if (it == byCell.end())
					continue;
				for (size_t g : it->second)
					if (const double d = (groups[g].mean() - p).norm();
					    d < bestD)
					{
						bestD = d;
						best = static_cast<int>(g);
					}
			}
		if (best < 0)
		{
			best = static_cast<int>(groups.size());
			groups.emplace_back();
			byCell[key(ci, cj)].push_back(groups.size() - 1);
		}
		groups[best].sum = groups[best].sum + p;
		groups[best].views.push_back(i);
	}
	std::vector<TSightingGroup> out;
	for (const auto& g : groups)
		out.push_back({g.mean(), g.views});
	std::stable_sort(
	    out.begin(), out.end(),
	    [](const auto& a, const auto& b)
	    { return a.views.size() > b.views.size(); });
	return out;
}

std::optional<std::vector<double>> voteBranches(
    const std::vector<TJunctionSighting>& sightings,
    const std::vector<size_t>& views, int minVoters, double share, double angle)
{
	std::vector<std::pair<double, int>> votes;  // bearing, views
	int voters = 0;
	for (size_t i : views)
	{
		const auto& v = sightings.at(i);
		if (v.branches.empty())
			continue;
		voters++;
		for (double b : v.branches)
		{
			auto it = std::find_if(
			    votes.begin(), votes.end(),
			    [&](const auto& q)
			    { return std::abs(wrapToPi(q.first - b)) < angle; });
			if (it == votes.end())
				votes.emplace_back(b, 1);
			else
			{
				it->second++;  // and the running mean of the bearing
				it->first =
				    wrapToPi(it->first + wrapToPi(b - it->first) / it->second);
			}
		}
	}
	std::vector<double> branches;
	for (const auto& [b, n] : votes)
		if (n >= share * voters)
			branches.push_back(b);
	if (voters < minVoters || branches.size() < 3 || branches.size() > 4)
		return std::nullopt;
	return branches;
}

namespace
{
// Edge `e` ended at a node whose frame was `from` and now ends at one
// whose frame is `to` (odometry frame): its relative pose, and its
// polyline when it starts there, re-expressed.
void moveEdgeEnd(
    TGvgEdge& e, bool start, const CPose2D& from, const CPose2D& to)
{
	const CPose2D toInFrom = to - from;
	if (start)
	{
		e.relPose.mean = (CPose2D() - toInFrom) + CPose2D(e.relPose.mean);
		for (auto& q : e.polyline)
		{
			double wx, wy, lx, ly;
			from.composePoint(q.x, q.y, wx, wy);
			to.inverseComposePoint(wx, wy, lx, ly);
			q = TPoint2D(lx, ly);
		}
	}
	else
		e.relPose.mean = CPose2D(e.relPose.mean) + toInFrom;
}
}  // namespace

void moveNode(TGvgGraph& g, uint32_t id, const TPose2D& pose)
{
	ASSERT_LT_(id, g.nodes.size());
	const CPose2D from(g.nodes[id].pose), to(pose);
	for (auto& e : g.edges)
	{
		if (e.from == id)
			moveEdgeEnd(e, true, from, to);
		if (e.to == id)
			moveEdgeEnd(e, false, from, to);
	}
	g.nodes[id].pose = pose;
	g.nodes[id].mapPose = pose;
}

uint32_t insertJunction(
    TGvgGraph& g, uint32_t near, int exit, TMeetPoint p, int back, int on)
{
	ASSERT_LT_(near, g.nodes.size());
	ASSERT_(exit >= 0 && exit < static_cast<int>(g.nodes[near].exits.size()));
	ASSERT_(back >= 0 && back < static_cast<int>(p.exits.size()));
	ASSERT_(on < static_cast<int>(p.exits.size()) && on != back);
	p.id = static_cast<uint32_t>(g.nodes.size());
	g.nodes.push_back(p);
	const CPose2D nearPose(g.nodes[near].pose), newPose(p.pose);
	const CPose2D newInNear = newPose - nearPose;
	const double gap = std::hypot(newInNear.x(), newInNear.y());
	const int edge = g.nodes[near].exits[exit].edge;
	if (edge >= 0 && on >= 0)
	{
		// Measured from or to near: now from or to p, in p's frame.
		auto& e = g.edges.at(edge);
		const bool start = e.from == near;
		moveEdgeEnd(e, start, nearPose, newPose);
		(start ? e.from : e.to) = p.id;
		e.length = std::max(e.length - gap, 0.0);
		g.nodes[p.id].exits[on].edge = edge;
	}
	TGvgEdge link;
	link.id = static_cast<uint32_t>(g.edges.size());
	link.from = near;
	link.to = p.id;
	link.length = gap;
	link.polyline = {{0, 0}, TPoint2D(newInNear.x(), newInNear.y())};
	// Both ends seen in the same views: as certain as a node's position.
	link.relPose.mean = newInNear;
	link.relPose.cov.setZero();
	link.relPose.cov(0, 0) = link.relPose.cov(1, 1) = 0.05 * 0.05;
	link.relPose.cov(2, 2) = mrpt::DEG2RAD(0.5) * mrpt::DEG2RAD(0.5);
	g.edges.push_back(link);
	auto& b = g.nodes[p.id].exits[back];
	b.edge = static_cast<int32_t>(link.id);
	b.explored = true;
	auto& k = g.nodes[near].exits[exit];
	k.edge = static_cast<int32_t>(link.id);
	k.explored = true;
	return p.id;
}

namespace
{
double off(double a, double b)
{
	return std::abs(wrapToPi(a - b));
}
double bearingTo(const TPoint2D& from, const TPoint2D& to)
{
	return std::atan2(to.y - from.y, to.x - from.x);
}
// Whether bearings `a` and `b` are the same ways: as many, each of `a`
// paired with one of `b` within `angle`.
bool sameWays(
    const std::vector<double>& a, const std::vector<double>& b, double angle)
{
	if (a.size() != b.size())
		return false;
	std::vector<bool> used(b.size(), false);
	for (double x : a)
	{
		int best = -1;
		double bestAngle = angle;
		for (size_t k = 0; k < b.size(); k++)
			if (const double d = off(b[k], x); !used[k] && d < bestAngle)
				best = static_cast<int>(k), bestAngle = d;
		if (best < 0)
			return false;
		used[best] = true;
	}
	return true;
}

std::vector<double> exitBearings(const TMeetPoint& n)
{
	std::vector<double> b;
	for (const auto& e : n.exits)
		b.push_back(e.bearing);
	return b;
}

// A node's own views: the largest of `groups` (largest first) within
// `radius` of it.
const TSightingGroup* ownGroupOf(
    const std::vector<TSightingGroup>& groups, const TMeetPoint& n,
    double radius)
{
	for (const auto& G : groups)
		if (std::hypot(G.mean.x - n.pose.x, G.mean.y - n.pose.y) < radius)
			return &G;
	return nullptr;
}

// Edge `e`'s polyline in the odometry frame, from its end at `node`.
std::vector<TPoint2D> wayFrom(
    const TGvgGraph& g, const TGvgEdge& e, uint32_t node)
{
	const CPose2D origin(g.nodes[e.from].pose);
	std::vector<TPoint2D> way;
	for (const auto& q : e.polyline)
	{
		double x, y;
		origin.composePoint(q.x, q.y, x, y);
		way.emplace_back(x, y);
	}
	if (e.to == node && e.from != node)
		std::reverse(way.begin(), way.end());
	return way;
}

// A bend seen as a junction in `views`: its third branch, if the check
// allows it.
bool restoreBend(
    TGvgGraph& g, uint32_t node, const std::vector<TJunctionSighting>& s,
    const std::vector<size_t>& views, const TSeenJunctionParams& p,
    const TBranchCheck& check, const std::function<void(TMeetPoint&)>& retype)
{
	const auto branches =
	    voteBranches(s, views, p.views, p.branchShare, p.branchAngle);
	if (!branches || branches->size() != 3)
		return false;
	std::vector<double> more;  // the two exits among them, and one more
	for (double b : *branches)
	{
		bool known = false;
		for (const auto& e : g.nodes[node].exits)
			known |= off(e.bearing, b) <= p.linkAngle;
		if (!known)
			more.push_back(b);
	}
	if (more.size() != 1)
		return false;
	TExit e;
	e.bearing = more[0];
	e.explored = true;
	g.nodes[node].exits.push_back(e);
	if (check &&
	    !check(g, node, static_cast<int>(g.nodes[node].exits.size()) - 1))
	{
		g.nodes[node].exits.pop_back();
		return false;
	}
	retype(g.nodes[node]);
	return true;
}

// Whether group `G`, near node `n`, is another junction than n: as many
// ways as n's exits but other ones, and seen at least as often as n's own
// junction (the largest group within minDistance of n with n's ways).
bool isAnotherJunction(
    const TSightingGroup& G, const std::vector<TSightingGroup>& groups,
    const std::vector<TJunctionSighting>& s, const TMeetPoint& n,
    const TSeenJunctionParams& p)
{
	const auto exits = exitBearings(n);
	const auto waysOf = [&](const TSightingGroup& H)
	{ return voteBranches(s, H.views, p.views, p.branchShare, p.branchAngle); };
	const auto ways = waysOf(G);
	if (!ways || ways->size() != exits.size() ||
	    sameWays(*ways, exits, p.linkAngle))
		return false;
	for (const auto& H : groups)  // largest first
		if (&H != &G && std::hypot(H.mean.x - n.pose.x, H.mean.y - n.pose.y) <
		                    p.minDistance)
			if (const auto w = waysOf(H); w && sameWays(*w, exits, p.linkAngle))
				return G.views.size() >= H.views.size();
	return true;
}

// The junction seen in `views` at `at` beside node `near` (see
// addSeenJunctions()); its id, or nullopt when its branches do not fit.
std::optional<uint32_t> addJunction(
    TGvgGraph& g, uint32_t near, const TPoint2D& at,
    const std::vector<TJunctionSighting>& s, const std::vector<size_t>& views,
    const TSeenJunctionParams& p, const TBranchCheck& check,
    const std::function<void(TMeetPoint&)>& retype)
{
	const auto seen =
	    voteBranches(s, views, p.views, p.branchShare, p.branchAngle);
	if (!seen)
		return std::nullopt;
	const std::vector<double>& branches = *seen;
	const TPoint2D from(g.nodes[near].pose.x, g.nodes[near].pose.y);
	auto nearestOf = [&](double b, int skip)
	{
		int best = -1;
		for (int k = 0; k < static_cast<int>(branches.size()); k++)
			if (k != skip &&
			    (best < 0 || off(branches[k], b) < off(branches[best], b)))
				best = k;
		return best;
	};
	// The branch back to the recorded junction and that junction's exit
	// towards it.
	const int back = nearestOf(bearingTo(at, from), -1);
	const int k = nearestExit(g.nodes[near], bearingTo(from, at));
	if (back < 0 || k < 0 ||
	    off(branches[back], bearingTo(at, from)) > p.linkAngle ||
	    off(g.nodes[near].exits[k].bearing, bearingTo(from, at)) > p.linkAngle)
		return std::nullopt;
	// The edge through that exit passed the new junction: it goes on along
	// the branch nearest to where it is linkBeyond beyond it.
	int on = -1;
	if (const int edge = g.nodes[near].exits[k].edge; edge >= 0)
	{
		const auto& e = g.edges.at(edge);
		if (e.from == e.to || (e.from != near && e.to != near))
			return std::nullopt;
		const auto way = wayFrom(g, e, near);
		const double gap = (at - from).norm();
		const auto beyond = std::find_if(
		    way.begin(), way.end(),
		    [&](const TPoint2D& q)
		    { return (q - from).norm() >= gap + p.linkBeyond; });
		if (beyond == way.end())
			return std::nullopt;
		on = nearestOf(bearingTo(at, *beyond), back);
		if (on < 0 || off(branches[on], bearingTo(at, *beyond)) > p.linkAngle)
			return std::nullopt;
	}

	TMeetPoint n;
	n.pose = TPose2D(at.x, at.y, bearingTo(from, at));  // as if come from it
	n.mapPose = n.pose;
	n.observations = static_cast<uint32_t>(views.size());
	n.visits = 1;
	n.firstSeen = std::numeric_limits<double>::infinity();
	for (size_t i : views)
	{
		n.clearance += s[i].clearance / views.size();
		n.firstSeen = std::min(n.firstSeen, s[i].time);
	}
	for (double b : branches)
	{
		TExit e;
		e.bearing = b;
		e.explored = true;  // the run is over; the check says otherwise
		n.exits.push_back(e);
	}
	n.id = static_cast<uint32_t>(g.nodes.size());
	if (check)
	{
		g.nodes.push_back(n);
		bool ok = true;
		for (int b = 0; b < static_cast<int>(branches.size()); b++)
			ok = ok && (b == back || b == on || check(g, n.id, b));
		g.nodes.pop_back();
		if (!ok)
			return std::nullopt;
	}
	retype(n);
	return insertJunction(g, near, k, n, back, on);
}
}  // namespace

TSeenJunctionChanges addSeenJunctions(
    TGvgGraph& g, const std::vector<TJunctionSighting>& sightings,
    const TSeenJunctionParams& p, const TBranchCheck& newCheck,
    const TBranchCheck& bendCheck,
    const std::function<void(TMeetPoint&)>& retype,
    const std::vector<TPoint2D>& dropped)
{
	TSeenJunctionChanges changes;
	if (p.views <= 0 || sightings.empty())
		return changes;
	const auto groups = groupSightings(sightings, p.cluster);
	const size_t minViews = static_cast<size_t>(p.views);
	auto ownGroup = [&](const TMeetPoint& n)
	{ return ownGroupOf(groups, n, p.minDistance); };
	// Bends first: a junction whose third branch was never driven and was
	// dropped, seen with it all along, gets it back.
	if (p.restoreBends)
		for (size_t i = 0; i < g.nodes.size(); i++)
			if (g.nodes[i].exits.size() == 2)
				if (const auto* own = ownGroup(g.nodes[i]);
				    own && own->views.size() >= minViews &&
				    restoreBend(
				        g, static_cast<uint32_t>(i), sightings, own->views, p,
				        bendCheck, retype))
					changes.bends.push_back(static_cast<uint32_t>(i));
	// Until none is added: a junction beside one added in this pass (the
	// groups go largest first) is judged from that one (Intel's hall fork
	// (14.1, 10.2), beyond the open-space vertex (13.8, 9.7) from the T
	// junction (12.7, 10.0)).
	for (size_t before = std::numeric_limits<size_t>::max();
	     before != changes.added.size();)
	{
		before = changes.added.size();
		for (const auto& G : groups)
		{
			if (G.views.size() < minViews)
				break;
			int near = -1;
			double nearD = std::numeric_limits<double>::infinity();
			for (const auto& n : g.nodes)
				if (const double d =
				        std::hypot(n.pose.x - G.mean.x, n.pose.y - G.mean.y);
				    d < nearD)
				{
					nearD = d;
					near = static_cast<int>(n.id);
				}
			// Near enough to have been taken for it (or a candidate dropped
			// there, then none of its branches into a pocket: Freiburg 079's
			// corridor end at (6.1, 11.4), a bend beside one), and seen about
			// as often.
			const bool wasCandidate = std::any_of(
			    dropped.begin(), dropped.end(),
			    [&](const TPoint2D& q)
			    { return (q - G.mean).norm() < p.candidateRadius; });
			const double maxD =
			    wasCandidate ? std::max(p.maxDistance, p.candidateMaxDistance)
			                 : p.maxDistance;
			if (near < 0 || nearD > maxD || g.nodes[near].exits.size() < 3)
				continue;
			const auto* own = ownGroup(g.nodes[near]);
			if (nearD < p.minDistance)
			{
				// Nearer only as another junction (Intel's hall fork (14.1,
				// 10.2), 0.5 m from the open-space vertex beside it).
				if (nearD < p.minDistanceOtherWays ||
				    !isAnotherJunction(G, groups, sightings, g.nodes[near], p))
					continue;
			}
			else if (
			    !wasCandidate &&
			    G.views.size() < p.share * (own ? own->views.size() : 1))
				continue;
			if (const auto id = addJunction(
			        g, static_cast<uint32_t>(near), G.mean, sightings, G.views,
			        p, nearD > p.maxDistance ? bendCheck : newCheck, retype))
				changes.added.push_back(*id);
		}
	}
	// Junctions placed off: beside a junction node whose own views are few,
	// a group seen relocateShare times as often, no node near it, all its
	// branches the node's exits: the node is that junction, recorded where
	// fewer views put it.
	for (size_t i = 0; p.relocateShare > 0 && i < g.nodes.size(); i++)
	{
		const auto& n = g.nodes[i];
		if (n.exits.size() < 3)
			continue;
		const auto* own = ownGroup(n);
		const double needed =
		    p.relocateShare * std::max<size_t>(own ? own->views.size() : 0, 1);
		for (const auto& G : groups)  // largest first
		{
			if (G.views.size() < minViews || G.views.size() < needed)
				break;
			const double d =
			    std::hypot(G.mean.x - n.pose.x, G.mean.y - n.pose.y);
			bool taken = false;
			for (const auto& m : g.nodes)
				taken |= std::hypot(G.mean.x - m.pose.x, G.mean.y - m.pose.y) <
				         p.minDistance;
			if (d < p.minDistance || d > p.maxDistance || taken)
				continue;
			const auto branches = voteBranches(
			    sightings, G.views, p.views, p.branchShare, p.branchAngle);
			bool fits = branches.has_value();
			for (size_t b = 0; fits && b < branches->size(); b++)
			{
				bool exit = false;
				for (const auto& e : n.exits)
					exit |= off(e.bearing, (*branches)[b]) <= p.linkAngle;
				fits = exit;
			}
			if (!fits)
				continue;
			moveNode(
			    g, static_cast<uint32_t>(i),
			    TPose2D(G.mean.x, G.mean.y, n.pose.phi));
			changes.moved.push_back(static_cast<uint32_t>(i));
			break;
		}
	}
	return changes;
}

void mergeNodes(TGvgGraph& g, uint32_t keep, uint32_t drop, double linkAngle)
{
	ASSERT_(keep != drop && keep < g.nodes.size() && drop < g.nodes.size());
	const CPose2D dropPose(g.nodes[drop].pose), keepPose(g.nodes[keep].pose);
	const TPoint2D at(keepPose.x(), keepPose.y());
	// The edges between the two go; keep's exits through them are free.
	std::vector<bool> gone(g.edges.size(), false);
	for (const auto& e : g.edges)
		gone[e.id] = (e.from == keep && e.to == drop) ||
		             (e.from == drop && e.to == keep);
	for (auto& x : g.nodes[keep].exits)
		if (x.edge >= 0 && gone[x.edge])
			x.edge = -1;
	// drop's other edges (revisit ones too, with no exit of their own) end
	// at keep.
	for (auto& e : g.edges)
	{
		if (gone[e.id])
			continue;
		if (e.from == drop)
			moveEdgeEnd(e, true, dropPose, keepPose), e.from = keep;
		if (e.to == drop)
			moveEdgeEnd(e, false, dropPose, keepPose), e.to = keep;
	}
	// Each of drop's exits is keep's exit in its direction (from keep, to
	// where its edge is 1 m beyond drop, else its far end), or a new one.
	const double beyond =
	    (TPoint2D(dropPose.x(), dropPose.y()) - at).norm() + 1.0;
	for (const auto& x : g.nodes[drop].exits)
	{
		if (x.edge >= 0 && gone[x.edge])
			continue;
		double bearing = x.bearing;
		if (x.edge >= 0)
		{
			const auto way = wayFrom(g, g.edges[x.edge], keep);
			const auto far = std::find_if(
			    way.begin(), way.end(),
			    [&](const TPoint2D& q) { return (q - at).norm() >= beyond; });
			if (far != way.end())
				bearing = bearingTo(at, *far);
			else if (!way.empty() && (way.back() - at).norm() > 0.1)
				bearing = bearingTo(at, way.back());
		}
		TExit* same = nullptr;
		for (auto& k : g.nodes[keep].exits)
			if (off(k.bearing, bearing) <= linkAngle &&
			    (!same || (same->edge >= 0 && k.edge < 0)))
				same = &k;
		if (same && same->edge < 0)
		{
			same->edge = x.edge;
			same->explored = same->explored || x.explored;
		}
		else if (!same)
		{
			TExit k = x;
			k.bearing = bearing;
			g.nodes[keep].exits.push_back(k);
		}
		// else: a second edge the same way (both reach the same place)
	}
	g.nodes[keep].visits += g.nodes[drop].visits;
	g.nodes[keep].firstSeen =
	    std::min(g.nodes[keep].firstSeen, g.nodes[drop].firstSeen);

	// Erase the edges and the node; shift the ids above them down.
	std::vector<int32_t> newEdge(g.edges.size(), -1);
	std::vector<TGvgEdge> edges;
	for (auto& e : g.edges)
		if (!gone[e.id])
		{
			newEdge[e.id] = static_cast<int32_t>(edges.size());
			e.id = static_cast<uint32_t>(edges.size());
			edges.push_back(std::move(e));
		}
	g.edges = std::move(edges);
	g.nodes.erase(g.nodes.begin() + drop);
	const auto shifted = [drop](uint32_t id)
	{ return id > drop ? id - 1 : id; };
	for (auto& n : g.nodes)
	{
		n.id = shifted(n.id);
		for (auto& x : n.exits)
			if (x.edge >= 0)
				x.edge = newEdge[x.edge];
	}
	for (auto& e : g.edges)
		e.from = shifted(e.from), e.to = shifted(e.to);
	for (auto& os : g.openSpaces)
	{
		os.anchor = shifted(os.anchor);
		std::vector<uint32_t> nodes;
		for (uint32_t n : os.nodes)
			if (n != drop)
				nodes.push_back(shifted(n));
		os.nodes = nodes;
	}
}

std::vector<TPoint2D> mergeWeakJunctions(
    TGvgGraph& g, const std::vector<TJunctionSighting>& sightings,
    const TSeenJunctionParams& p,
    const std::function<void(TMeetPoint&)>& retype)
{
	std::vector<TPoint2D> merged;
	if (p.views <= 0 || sightings.empty())
		return merged;
	const auto groups = groupSightings(sightings, p.cluster);
	const auto ownViews = [&](const TMeetPoint& n) -> size_t
	{
		const auto* own = ownGroupOf(groups, n, p.minDistance);
		return own ? own->views.size() : 0;
	};
	const auto isOpen = [](const TMeetPoint& n)
	{ return n.type == laser::TMeetPointType::OpenSpace; };
	for (bool again = true; again;)
	{
		again = false;
		std::vector<size_t> views;
		for (const auto& n : g.nodes)
			views.push_back(ownViews(n));
		// Whether `weak` is a shadow of `strong` (both junctions).
		const auto shadow =
		    [&](const TMeetPoint& weak, const TMeetPoint& strong)
		{
			if (weak.id == strong.id || weak.exits.size() < 3 ||
			    strong.exits.size() < 3)
				return false;
			const double d = std::hypot(
			    strong.pose.x - weak.pose.x, strong.pose.y - weak.pose.y);
			const double ratio = static_cast<double>(views[strong.id]) /
			                     std::max<size_t>(views[weak.id], 1);
			const bool open = isOpen(weak) && isOpen(strong) &&
			                  p.mergeShare > 0 && d < p.mergeDistance &&
			                  ratio >= p.mergeShare;
			const bool any = p.mergeAnyShare > 0 && d < p.mergeAnyDistance &&
			                 ratio >= p.mergeAnyShare;
			const bool same =
			    p.mergeSameShare > 0 && d < p.mergeAnyDistance &&
			    ratio >= p.mergeSameShare &&
			    sameWays(exitBearings(weak), exitBearings(strong), p.linkAngle);
			return open || any || same;
		};
		// The weakest node that is the shadow of another; into the
		// strongest such.
		int drop = -1, keep = -1;
		for (const auto& d : g.nodes)
		{
			if (drop >= 0 && views[d.id] >= views[drop])
				continue;
			int best = -1;
			for (const auto& k : g.nodes)
				if (shadow(d, k) && (best < 0 || views[k.id] > views[best]))
					best = static_cast<int>(k.id);
			if (best >= 0)
				drop = static_cast<int>(d.id), keep = best;
		}
		if (drop < 0)
			break;
		merged.emplace_back(g.nodes[drop].pose.x, g.nodes[drop].pose.y);
		mergeNodes(
		    g, static_cast<uint32_t>(keep), static_cast<uint32_t>(drop),
		    p.linkAngle);
		retype(g.nodes[keep > drop ? keep - 1 : keep]);
		again = true;
	}
	return merged;
}

}  // namespace gvgmap::gvg
