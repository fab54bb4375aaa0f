#include <gvgmap/gvg/junctionMatching.h>
#include <gvgmap/sim/truthEval.h>
#include <gvgmap/topo/textIo.h>
#include <mrpt/core/exceptions.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <sstream>

namespace gvgmap::sim
{
using laser::TMeetPointType;
using mrpt::math::TPoint2D;

std::string coarseMapType(const gvg::TMeetPoint& n)
{
	switch (n.type)
	{
		case TMeetPointType::TJunctionLeft:
		case TMeetPointType::TJunctionRight:
		case TMeetPointType::TJunctionEnd:
			return "t_junction";
		case TMeetPointType::Crossing:
			return "crossing";
		case TMeetPointType::DeadEnd:
		case TMeetPointType::ObstacleBlocking:
			return "dead_end";
		case TMeetPointType::OpenSpace:
			return "open_space";
		default:
			return trueTypeForDegree(n.degree);
	}
}

namespace
{
// Matches the selected map nodes and true meet-points.
TTruthPointStats matchSubsets(
    const gvg::TGvgGraph& map, const TTrueGvg& truth, bool junctionsOnly,
    double radius)
{
	std::vector<TPoint2D> det, ref;
	std::vector<uint32_t> detId, refId;
	for (const auto& n : map.nodes)
		if (!junctionsOnly || n.degree >= 3)
		{
			det.emplace_back(n.mapPose.x, n.mapPose.y);
			detId.push_back(n.id);
		}
	for (const auto& m : truth.meetPoints)
		if (!junctionsOnly || m.degree >= 3)
		{
			ref.push_back(m.position);
			refId.push_back(m.id);
		}
	const gvg::TMatchStats ms = gvg::matchPoints(det, ref, radius);
	TTruthPointStats s;
	s.map_count = det.size();
	s.truth_count = ref.size();
	s.matched = ms.true_positives;
	s.precision = ms.precision;
	s.recall = ms.recall;
	s.f1 = ms.f1;
	s.median_error = ms.median_error;
	s.max_error = ms.max_error;
	std::vector<bool> usedDet(det.size(), false), usedRef(ref.size(), false);
	for (const auto& [d, r] : ms.matches)
	{
		s.matches.emplace_back(detId[d], refId[r]);
		s.errors.push_back(
		    std::hypot(det[d].x - ref[r].x, det[d].y - ref[r].y));
		usedDet[d] = usedRef[r] = true;
	}
	for (size_t i = 0; i < det.size(); i++)
		if (!usedDet[i])
			s.unmatched_map.push_back(detId[i]);
	for (size_t i = 0; i < ref.size(); i++)
		if (!usedRef[i])
			s.unmatched_truth.push_back(refId[i]);
	std::sort(s.unmatched_map.begin(), s.unmatched_map.end());
	std::sort(s.unmatched_truth.begin(), s.unmatched_truth.end());
	return s;
}

// `all` restricted on the truth side to the corridor junctions.
TTruthPointStats corridorSubset(
    const TTruthPointStats& all, const TTrueGvg& truth)
{
	auto corridor = [&](uint32_t id)
	{ return truth.meetPoints.at(id).type != "open_space"; };
	TTruthPointStats s;
	s.map_count = all.map_count;
	s.precision = all.precision;
	s.unmatched_map = all.unmatched_map;
	for (const auto& m : truth.meetPoints)
		if (m.degree >= 3 && corridor(m.id))
			s.truth_count++;
	for (size_t i = 0; i < all.matches.size(); i++)
		if (corridor(all.matches[i].second))
		{
			s.matches.push_back(all.matches[i]);
			s.errors.push_back(all.errors[i]);
		}
	for (uint32_t id : all.unmatched_truth)
		if (corridor(id))
			s.unmatched_truth.push_back(id);
	s.matched = s.matches.size();
	if (s.truth_count)
		s.recall = static_cast<double>(s.matched) / s.truth_count;
	s.f1 = s.precision + s.recall > 0
	           ? 2 * s.precision * s.recall / (s.precision + s.recall)
	           : 0;
	if (!s.errors.empty())
	{
		// Sorted already: the matching accepts pairs by increasing distance.
		const auto& e = s.errors;
		const size_t n = e.size();
		s.median_error = n % 2 ? e[n / 2] : 0.5 * (e[n / 2 - 1] + e[n / 2]);
		s.max_error = e.back();
	}
	return s;
}

std::pair<uint32_t, uint32_t> unordered(uint32_t a, uint32_t b)
{
	return {std::min(a, b), std::max(a, b)};
}
}  // namespace

TTruthEval evaluateAgainstTruth(
    const gvg::TGvgGraph& map, const TTrueGvg& truth,
    const TTruthEvalOptions& o)
{
	ASSERT_(o.radius >= 0);
	TTruthEval ev;
	ev.meetPoints = matchSubsets(map, truth, false, o.radius);
	ev.junctions = matchSubsets(map, truth, true, o.radius);
	ev.corridorJunctions = corridorSubset(ev.junctions, truth);

	// Map node id -> true meet-point id.
	std::map<uint32_t, uint32_t> trueOf;
	for (const auto& [mid, tid] : ev.meetPoints.matches)
	{
		trueOf[mid] = tid;
		const gvg::TMeetPoint* n = map.node(mid);
		ev.type_compared++;
		if (n && coarseMapType(*n) == truth.meetPoints.at(tid).type)
			ev.type_correct++;
	}
	ev.type_accuracy =
	    ev.type_compared
	        ? static_cast<double>(ev.type_correct) / ev.type_compared
	        : std::numeric_limits<double>::quiet_NaN();

	// True edges by node pair, each usable once.
	std::map<std::pair<uint32_t, uint32_t>, std::deque<uint32_t>> free;
	for (const auto& e : truth.edges)
		free[unordered(e.from, e.to)].push_back(e.id);
	ev.map_edges = map.edges.size();
	ev.true_edges = truth.edges.size();
	for (const auto& e : map.edges)
	{
		const auto f = trueOf.find(e.from), t = trueOf.find(e.to);
		bool ok = false;
		if (f != trueOf.end() && t != trueOf.end())
		{
			auto it = free.find(unordered(f->second, t->second));
			if (it != free.end() && !it->second.empty())
			{
				it->second.pop_front();
				ok = true;
			}
		}
		if (ok)
			ev.matched_edges++;
		else
			ev.unmatched_map_edges.push_back(e.id);
	}
	for (const auto& [pair, ids] : free)
		ev.unmatched_true_edges.insert(
		    ev.unmatched_true_edges.end(), ids.begin(), ids.end());
	std::sort(ev.unmatched_true_edges.begin(), ev.unmatched_true_edges.end());
	std::sort(ev.unmatched_map_edges.begin(), ev.unmatched_map_edges.end());
	if (ev.map_edges)
		ev.edge_precision =
		    static_cast<double>(ev.matched_edges) / ev.map_edges;
	if (ev.true_edges)
		ev.edge_recall = static_cast<double>(ev.matched_edges) / ev.true_edges;

	ev.topology_equal = ev.meetPoints.unmatched_map.empty() &&
	                    ev.meetPoints.unmatched_truth.empty() &&
	                    ev.unmatched_map_edges.empty() &&
	                    ev.unmatched_true_edges.empty();
	return ev;
}

namespace
{
std::string idList(const std::vector<uint32_t>& v)
{
	std::string s = "[";
	for (size_t i = 0; i < v.size(); i++)
		s += (i ? ", " : "") + std::to_string(v[i]);
	return s + "]";
}

void writePointStats(std::ostream& s, const TTruthPointStats& p)
{
	using topo::jsonNumber;
	s << "{\"map\": " << p.map_count << ", \"truth\": " << p.truth_count
	  << ", \"matched\": " << p.matched
	  << ", \"precision\": " << jsonNumber(p.precision)
	  << ", \"recall\": " << jsonNumber(p.recall)
	  << ", \"f1\": " << jsonNumber(p.f1)
	  << ", \"median_error_m\": " << jsonNumber(p.median_error)
	  << ", \"max_error_m\": " << jsonNumber(p.max_error)
	  << ",\n    \"unmatched_map\": " << idList(p.unmatched_map)
	  << ", \"unmatched_truth\": " << idList(p.unmatched_truth)
	  << ",\n    \"matches\": [";
	for (size_t i = 0; i < p.matches.size(); i++)
		s << (i ? ", [" : "[") << p.matches[i].first << ", "
		  << p.matches[i].second << ", " << jsonNumber(p.errors[i]) << "]";
	s << "]}";
}
}  // namespace

std::string truthEvalToJson(const TTruthEval& e, const TTruthEvalOptions& o)
{
	using topo::jsonNumber;
	std::ostringstream s;
	s << "{\n  \"reference\": \"ground-truth GVG of the simulated world\",\n"
	  << "  \"radius_m\": " << jsonNumber(o.radius) << ",\n  \"meet_points\": ";
	writePointStats(s, e.meetPoints);
	s << ",\n  \"junctions\": ";
	writePointStats(s, e.junctions);
	s << ",\n  \"corridor_junctions\": ";
	writePointStats(s, e.corridorJunctions);
	s << ",\n  \"type_accuracy\": " << jsonNumber(e.type_accuracy)
	  << ",\n  \"type_compared\": " << e.type_compared
	  << ",\n  \"type_correct\": " << e.type_correct
	  << ",\n  \"edges\": {\"map\": " << e.map_edges
	  << ", \"truth\": " << e.true_edges << ", \"matched\": " << e.matched_edges
	  << ", \"precision\": " << jsonNumber(e.edge_precision)
	  << ", \"recall\": " << jsonNumber(e.edge_recall)
	  << ",\n    \"unmatched_map\": " << idList(e.unmatched_map_edges)
	  << ", \"unmatched_truth\": " << idList(e.unmatched_true_edges)
	  << "},\n  \"topology_equal\": " << (e.topology_equal ? "true" : "false")
	  << "\n}\n";
	return s.str();
}

std::vector<topo::TDetailTile> junctionDisagreements(
    const gvg::TGvgGraph& graph, const TTrueGvg& truth,
    const TTruthPointStats& s)
{
	std::vector<mrpt::math::TPoint2D> detected, reference;
	std::map<uint32_t, int> mapIndex, trueIndex;
	const auto mapPoint = [&](uint32_t id)
	{
		if (!mapIndex.count(id))
		{
			mapIndex[id] = static_cast<int>(detected.size());
			for (const auto& n : graph.nodes)
				if (n.id == id)
					detected.emplace_back(n.mapPose.x, n.mapPose.y);
		}
		return mapIndex[id];
	};
	const auto truePoint = [&](uint32_t id)
	{
		if (!trueIndex.count(id))
		{
			trueIndex[id] = static_cast<int>(reference.size());
			for (const auto& m : truth.meetPoints)
				if (m.id == id)
					reference.push_back(m.position);
		}
		return trueIndex[id];
	};
	std::vector<std::pair<int, int>> pairs;
	for (const auto& [m, t] : s.matches)
		pairs.emplace_back(mapPoint(m), truePoint(t));
	for (uint32_t m : s.unmatched_map)
		mapPoint(m);
	for (uint32_t t : s.unmatched_truth)
		truePoint(t);
	return topo::disagreementTiles(detected, reference, pairs);
}

}  // namespace gvgmap::sim
