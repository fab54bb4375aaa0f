#include <gvgmap/laser/scanRepair.h>
#include <gvgmap/mapping/referenceEval.h>
#include <gvgmap/obs/readers.h>
#include <gvgmap/topo/textIo.h>
#include <mrpt/obs/CObservation2DRangeScan.h>

#include <sstream>
#include <stdexcept>

namespace gvgmap::mapping
{
TReferenceEval evaluateAgainstLog(
    const gvg::TGvgGraph& map, const std::string& logPath,
    const TReferenceEvalOptions& o)
{
	TReferenceEval ev;
	auto reader = obs::openInput(logPath);
	std::vector<gvg::TPosedScan> scans;
	std::string label;
	obs::TInputItem it;
	while (reader->next(it))
	{
		auto s = std::dynamic_pointer_cast<mrpt::obs::CObservation2DRangeScan>(
		    it.obs);
		if (!s || !it.hasTruth)
			continue;
		if (label.empty())
			label = s->sensorLabel;
		if (s->sensorLabel != label)
			continue;
		if (!obs::isPossiblePose(it.truth) ||
		    !laser::repairScan(*s).unusable.empty())
		{
			ev.skippedScans++;
			continue;
		}
		gvg::TPosedScan ps;
		ps.robotPose = it.truth;
		const size_t n = s->getScanSize();
		ps.ranges.resize(n);
		ps.valid.resize(n);
		for (size_t i = 0; i < n; i++)
		{
			ps.ranges[i] = s->getScanRange(i);
			ps.valid[i] = s->getScanRangeValidity(i);
		}
		if (!s->rightToLeft)
		{
			std::reverse(ps.ranges.begin(), ps.ranges.end());
			std::reverse(ps.valid.begin(), ps.valid.end());
		}
		ps.aperture = s->aperture;
		ps.angleFirst = s->sensorPose.yaw() - s->aperture / 2;
		ps.maxRange = s->maxRange;
		scans.push_back(std::move(ps));
		ev.path.push_back(it.truth);
	}
	ev.partial = reader->partial();
	ev.error = topo::printable(reader->error());  // garbage class names
	if (scans.empty())
		throw std::runtime_error(
		    ev.partial ? ev.error
		               : logPath + ": no scan with a known (true) pose");
	ev.scans = scans.size();
	mrpt::math::TPoint2D origin;
	const cv::Mat1b freeMask =
	    gvg::buildFreeMaskFromScans(scans, o.resolution, origin, o.grid);
	for (int r = 1; r + 1 < freeMask.rows; r++)
		for (int c = 1; c + 1 < freeMask.cols; c++)
			if (freeMask(r, c) && !(freeMask(r - 1, c) && freeMask(r + 1, c) &&
			                        freeMask(r, c - 1) && freeMask(r, c + 1)))
				ev.freeBorder.push_back(gvg::gridCellCentre(
				    c, r, freeMask.rows, o.resolution, origin));
	auto skOpts = o.skeleton;
	skOpts.resolution_m = o.resolution;
	const auto sk =
	    gvg::computeGridSkeleton(freeMask, o.resolution, origin, skOpts);
	std::vector<mrpt::math::TPoint2D> path;
	for (const auto& p : ev.path)
		path.emplace_back(p.x, p.y);
	for (const auto& j : gvg::junctionsNearPath(sk, path, o.path_distance))
		ev.reference.push_back(j.pos);
	for (const auto& n : map.nodes)
		if (n.degree >= 3)
			ev.detected.emplace_back(n.mapPose.x, n.mapPose.y);
	ev.stats = gvg::matchPoints(ev.detected, ev.reference, o.radius);
	return ev;
}

std::string evalToJson(const TReferenceEval& e, const TReferenceEvalOptions& o)
{
	using topo::jsonNumber;
	std::ostringstream s;
	const auto& st = e.stats;
	s << "{\n  \"reference\": \"grid Voronoi junctions of the logged poses\",\n"
	  << "  \"radius_m\": " << jsonNumber(o.radius)
	  << ",\n  \"path_distance_m\": " << jsonNumber(o.path_distance)
	  << ",\n  \"scans\": " << e.scans
	  << ",\n  \"skipped_scans\": " << e.skippedScans
	  << ",\n  \"partial\": " << (e.partial ? "true" : "false")
	  << ",\n  \"error\": " << topo::jsonQuote(e.error)
	  << ",\n  \"reference_meet_points\": " << e.reference.size()
	  << ",\n  \"detected_meet_points\": " << e.detected.size()
	  << ",\n  \"true_positives\": " << st.true_positives
	  << ",\n  \"false_positives\": " << st.false_positives
	  << ",\n  \"false_negatives\": " << st.false_negatives
	  << ",\n  \"precision\": " << jsonNumber(st.precision)
	  << ",\n  \"recall\": " << jsonNumber(st.recall)
	  << ",\n  \"f1\": " << jsonNumber(st.f1)
	  << ",\n  \"median_error_m\": " << jsonNumber(st.median_error)
	  << ",\n  \"max_error_m\": " << jsonNumber(st.max_error);
	// The points themselves, map frame, and the pairs: to see the misses.
	const auto points = [&](const char* name, const auto& pts)
	{
		s << ",\n  \"" << name << "\": [";
		for (size_t i = 0; i < pts.size(); i++)
			s << (i ? ", " : "") << "[" << jsonNumber(pts[i].x) << ", "
			  << jsonNumber(pts[i].y) << "]";
		s << "]";
	};
	points("reference_points", e.reference);
	points("detected_points", e.detected);
	s << ",\n  \"matches\": [";
	for (size_t i = 0; i < st.matches.size(); i++)
		s << (i ? ", " : "") << "[" << st.matches[i].first << ", "
		  << st.matches[i].second << "]";
	s << "]\n}\n";
	return s.str();
}

}  // namespace gvgmap::mapping
