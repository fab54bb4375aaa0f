#include <gvgmap/laser/scanRepair.h>
#include <gvgmap/mapping/CMapBuilderApp.h>
#include <gvgmap/mapping/warningLog.h>
#include <gvgmap/obs/CObservationGvgMeetPoint.h>
#include <gvgmap/obs/CObservationGvgScanFeatures.h>
#include <gvgmap/obs/readers.h>
#include <gvgmap/topo/CTopoMap.h>
#include <gvgmap/topo/exporters.h>
#include <gvgmap/topo/textIo.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/serialization/CArchive.h>
#include <mrpt/system/CTicTac.h>
#include <mrpt/system/progress.h>
#include <mrpt/system/string_utils.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

namespace gvgmap::mapping
{
using mrpt::poses::CPose2D;

std::atomic<bool> CMapBuilderApp::interruptRequested{false};

void TMapBuildOptions::loadFromConfigFile(
    const mrpt::config::CConfigFileBase& c)
{
	scans.loadFromConfigFile(c);
	icp.loadFromConfigFile(c, "icp_odometry");
	const std::string hs = "heading_correction";
	heading.loadFromConfigFile(c, hs);
	heading_on_corrected_inputs = c.read_bool(
	    hs, "heading_on_corrected_inputs", heading_on_corrected_inputs);
	builder.loadFromConfigFile(c, "gvg_builder");
	layout.loadFromConfigFile(c, "layout");
	openSpaces.loadFromConfigFile(c, "open_spaces");
	const std::string s = "output";
	// MRPT 2.5.8 reads "key = // comment" as the comment: an empty value
	// written with a comment must stay empty.
	laser_label = c.read_string(s, "laser_label", laser_label);
	laser_label =
	    mrpt::system::trim(laser_label.substr(0, laser_label.find("//")));
	MRPT_LOAD_CONFIG_VAR(render_every_n_scans, uint64_t, c, s);
	MRPT_LOAD_CONFIG_VAR(render_every_n_points, uint64_t, c, s);
	MRPT_LOAD_CONFIG_VAR(png_resolution, double, c, s);
	MRPT_LOAD_CONFIG_VAR(write_annotated_rawlog, bool, c, s);
	ASSERT_GE_(render_every_n_scans, 1U);
	ASSERT_GE_(render_every_n_points, 1U);
	ASSERT_GT_(png_resolution, 0.0);
}

void TMapBuildOptions::saveToConfigFile(mrpt::config::CConfigFileBase& c) const
{
	scans.saveToConfigFile(c);
	icp.saveToConfigFile(c, "icp_odometry");
	const std::string hs = "heading_correction";
	heading.saveToConfigFile(c, hs);
	c.write(
	    hs, "heading_on_corrected_inputs", heading_on_corrected_inputs,
	    mrpt::config::MRPT_SAVE_NAME_PADDING(),
	    mrpt::config::MRPT_SAVE_VALUE_PADDING(),
	    "also correct inputs that carry corrected poses (CARMEN "
	    "*-corrected logs)");
	builder.saveToConfigFile(c, "gvg_builder");
	layout.saveToConfigFile(c, "layout");
	openSpaces.saveToConfigFile(c, "open_spaces");
	const std::string s = "output";
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    laser_label, "laser to map with (empty: first seen)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(render_every_n_scans, "draw every n-th scan");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    render_every_n_points, "draw every n-th point of a scan");
	MRPT_SAVE_CONFIG_VAR_COMMENT(png_resolution, "[m/px] map.png resolution");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    write_annotated_rawlog, "write annotated.rawlog");
}

namespace
{
/** [m] layout prior on the node poses of corrected inputs (prior_sigma
 * "auto"): Intel's CARMEN junctions went from 0.65 to 0.69 precision and
 * recall, the median error from 0.43 to 0.14 m */
constexpr double kCorrectedPrior = 0.3;

// Writes annotated.rawlog in the input's layout: observations-only items
// are written at once, a sensory frame when the next one starts (its
// annotations are inserted then, after the reader is done with it).
class CAnnotatedRawlogWriter
{
public:
	explicit CAnnotatedRawlogWriter(const std::string& path)
	    : m_path(path), m_tmp(path + ".tmp")
	{
		if (!m_out.open(m_tmp, 1))
			throw std::runtime_error("Cannot write '" + m_tmp + "'");
	}
	void item(const obs::TInputItem& it)
	{
		if (it.sensoryFrame)
		{
			if (it.sensoryFrame != m_sf)
				flushFrame();
			m_sf = it.sensoryFrame;
			m_actions = it.actions;
			return;
		}
		flushFrame();
		mrpt::serialization::archiveFrom(m_out) << *it.obs;
	}
	void annotate(const mrpt::obs::CObservation::Ptr& o)
	{
		if (m_sf)
			m_pending.push_back(o);
		else
			mrpt::serialization::archiveFrom(m_out) << *o;
	}
	void finish()
	{
		flushFrame();
		m_out.close();
		std::filesystem::rename(m_tmp, m_path);
	}

private:
	void flushFrame()
	{
		if (!m_sf)
			return;
		for (auto& o : m_pending)
			m_sf->insert(o);
		auto arch = mrpt::serialization::archiveFrom(m_out);
		if (m_actions)
			arch << *m_actions;
		arch << *m_sf;
		m_sf.reset();
		m_actions.reset();
		m_pending.clear();
	}
	std::string m_path, m_tmp;
	mrpt::io::CFileGZOutputStream m_out;
	mrpt::obs::CSensoryFrame::Ptr m_sf;
	mrpt::obs::CActionCollection::Ptr m_actions;
	std::vector<mrpt::obs::CObservation::Ptr> m_pending;
};

struct TScanRecord
{
	CPose2D odometry;
	int anchor = -1;
	CPose2D anchorFrame;
	std::vector<mrpt::math::TPoint2D> points;  // robot frame, decimated
};

double median(std::vector<double> v)
{
	if (v.empty())
		return 0;
	std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
	return v[v.size() / 2];
}
}  // namespace

TMapBuildResult CMapBuilderApp::run(
    const std::string& input, const std::string& outDir)
{
	mrpt::system::CTicTac wall;
	TMapBuildResult res;
	res.input = input;
	auto reader = obs::openInput(input);  // throws "FILE: cannot open"
	res.format = reader->formatName();
	std::filesystem::create_directories(outDir);
	const std::string dir = outDir + "/";

	std::unique_ptr<CAnnotatedRawlogWriter> rawlogOut;
	if (options.write_annotated_rawlog)
		rawlogOut =
		    std::make_unique<CAnnotatedRawlogWriter>(dir + "annotated.rawlog");

	CScanProcessor processor(options.scans);
	std::optional<CIcpOdometry> icp;  // made at the first scan: mode auto
	CPose2D corrected;                // odometry corrected by scan matching
	// ... and its heading by the walls: the pose everything below uses
	std::optional<laser::CWallHeading> wallHeading;
	CPose2D pose, poseAtLastScan;
	gvg::CGvgBuilder builder(options.builder);
	gvg::COpenSpaceMapper openSpaces(options.openSpaces);
	builder.setSeenSpace(&openSpaces);
	TScanResult sr;
	CPose2D odo, odoAtLastScan;
	bool haveScan = false;
	std::vector<double> laserUs;
	std::vector<TScanRecord> records;
	std::string laserLabel = options.laser_label;
	std::set<std::string> otherLabels;          // scans skipped for their label
	std::map<std::string, size_t> classesRead;  // to say what a log holds
	mrpt::Clock::time_point lastStamp{};
	mrpt::system::CTicTac progressClock, scanClock;
	TWarningLog warnings;
	auto warn = [&](const std::string& w) { warnings.add(topo::printable(w)); };

	obs::TInputItem it;
	while (!interruptRequested && reader->next(it))
	{
		res.objects++;
		auto scan =
		    std::dynamic_pointer_cast<mrpt::obs::CObservation2DRangeScan>(
		        it.obs);
		// Before anything uses the scan, annotated.rawlog included (MRPT's
		// grids, and RawLogViewer's, choke on ranges of 1e30 m).
		const auto repair =
		    scan ? laser::repairScan(*scan) : laser::TScanRepair{};
		if (rawlogOut)
			rawlogOut->item(it);
		const auto where = [&]
		{
			return input + ": " +
			       (it.lineNumber
			            ? "line " + std::to_string(it.lineNumber)
			            : "object #" + std::to_string(it.objectIndex));
		};
		if (!obs::accumulateOdometry(it, odo))
			warn(
			    where() +
			    ": impossible odometry (not finite or beyond 100 km) ignored");
		if (it.hasTruth && !obs::isPossiblePose(it.truth))
		{
			warn(where() + ": impossible true pose ignored");
			it.hasTruth = false;
		}
		classesRead[it.obs->GetRuntimeClass()->className]++;
		if (!scan)
			continue;
		if (laserLabel.empty())
			laserLabel = scan->sensorLabel;
		if (scan->sensorLabel != laserLabel)
		{
			otherLabels.insert(scan->sensorLabel);
			continue;
		}
		if (!repair.unusable.empty())
		{
			warn(where() + ": " + repair.unusable + ": scan skipped");
			continue;
		}
		if (repair.impossibleRanges > 0)
			warn(
			    where() + ": " + std::to_string(repair.impossibleRanges) +
			    " ranges negative or beyond maxRange: ignored");
		if (haveScan && scan->timestamp < lastStamp)
			warn(where() + ": timestamp goes backwards");
		lastStamp = scan->timestamp;

		const CPose2D inc = haveScan ? odo - odoAtLastScan : CPose2D();
		if (haveScan && inc.norm() > options.builder.max_odometry_jump)
		{
			warn(
			    where() + ": odometry jump of " + std::to_string(inc.norm()) +
			    " m: path broken");
			processor.reset();
			icp->reset();
		}
		if (!icp)
			icp.emplace(options.icp, it.hasTruth);
		if (!wallHeading && options.heading.enabled &&
		    (!it.hasTruth || options.heading_on_corrected_inputs))
			wallHeading.emplace(
			    options.heading, options.scans.filter,
			    options.scans.segmentation);
		const CPose2D step = icp->correct(*scan, inc);
		corrected = haveScan ? corrected + step : odo;
		pose = wallHeading
		           ? CPose2D(wallHeading->update(*scan, corrected.asTPose()))
		           : corrected;
		const CPose2D poseStep = haveScan ? pose - poseAtLastScan : step;
		poseAtLastScan = pose;
		scanClock.Tic();
		processor.process(*scan, poseStep, sr);
		gvg::TBuilderInput in;
		in.timestamp = mrpt::Clock::toDouble(scan->timestamp);
		in.odometry = pose;
		in.localGvg = sr.localGvgComputed ? &sr.localGvg : nullptr;
		in.corridor = &sr.features.corridor;
		if (it.hasTruth)
			in.truth = it.truth;
		builder.processScan(in);
		laserUs.push_back(scanClock.Tac() * 1e6);
		res.localGvgScans += sr.localGvgComputed ? 1 : 0;
		openSpaces.insertScan(*scan, pose.asTPose());
		haveScan = true;
		odoAtLastScan = odo;
		res.scans++;
		if (sr.scan.points.empty())
		{
			res.emptyScans++;
			if (res.emptyScans <= 20)
				warn(where() + ": scan without any valid range");
		}

		// Plugin observations.
		auto f = std::make_shared<obs::CObservationGvgScanFeatures>();
		f->features = sr.features;
		f->timestamp = scan->timestamp;
		f->sensorLabel = "GVG_SCAN";
		f->sourceSensorLabel = scan->sensorLabel;
		if (rawlogOut)
			rawlogOut->annotate(f);
		for (uint32_t id : builder.lastConfirmed())
		{
			auto m = std::make_shared<obs::CObservationGvgMeetPoint>();
			m->meetPoint = builder.graph().nodes[id];
			m->timestamp = scan->timestamp;
			m->sensorLabel = "GVG_MEETPOINT";
			if (rawlogOut)
				rawlogOut->annotate(m);
		}

		TScanRecord rec;
		rec.odometry = pose;
		rec.anchor = builder.anchorNode();
		rec.anchorFrame = builder.anchorFrame();
		if (res.scans % options.render_every_n_scans == 0)
			for (size_t k = 0; k < sr.scan.points.size();
			     k += options.render_every_n_points)
				rec.points.emplace_back(
				    sr.scan.points[k].x, sr.scan.points[k].y);
		records.push_back(std::move(rec));
		if (it.hasTruth)
			res.truthTrajectory.push_back(it.truth);

		if (!quiet && progressClock.Tac() > 1.0)
		{
			progressClock.Tic();
			std::cerr << "\r[gvgmap-build] ";
			if (const double f = reader->progress(); f >= 0)
				std::cerr << mrpt::system::progress(f, 20) << " "
				          << static_cast<int>(100 * f) << "% | ";
			std::cerr << "scans " << res.scans << " | meet-points "
			          << builder.graph().nodes.size() << " | edges "
			          << builder.graph().edges.size()
			          << " | pending hypotheses " << builder.pendingTracks()
			          << "   " << std::flush;
		}
	}
	if (!quiet)
		std::cerr << "\r[gvgmap-build] scans " << res.scans << " | meet-points "
		          << builder.graph().nodes.size() << " | edges "
		          << builder.graph().edges.size() << "          \n";
	if (reader->partial())
	{
		res.partial = true;
		res.error = topo::printable(reader->error());  // garbage class names
	}
	if (interruptRequested)
	{
		res.partial = true;
		res.error = input + ": interrupted after " +
		            std::to_string(res.objects) + " objects";
	}
	for (const auto& w : reader->warnings())
		warn(w);
	if (res.scans == 0 && !otherLabels.empty())
	{
		std::string seen;
		for (const auto& l : otherLabels)
			seen += (seen.empty() ? "'" : ", '") + l + "'";
		const std::string none = input + ": no 2D scan labelled '" +
		                         laserLabel + "' (labels seen: " + seen + ")";
		warn(none);
		if (!res.partial)  // else the damage is the error
			res.error = none;
	}
	if (res.scans == 0 && otherLabels.empty() && !res.partial)
	{
		// E.g. MRPT's range-only or 3D sample rawlogs: say what is there.
		std::string held;
		for (const auto& [name, n] : classesRead)
			held +=
			    (held.empty() ? "" : ", ") + name + " x" + std::to_string(n);
		res.error =
		    input + ": no 2D laser scan (CObservation2DRangeScan) to map" +
		    (held.empty() ? std::string(": the file holds no observation")
		                  : "; it holds " + held);
		warn(res.error);
	}
	res.warnings = warnings.lines();
	res.warningCount = warnings.count();

	// Layout, then every scan placed through its anchor node.
	builder.finish();
	res.graph = builder.graph();
	openSpaces.recordOpenSpaces(
	    res.graph, options.builder.open_space_clearance);
	gvg::TLayoutOptions layout = options.layout;
	if (layout.prior_sigma < 0)
		layout.prior_sigma = res.truthTrajectory.empty() ? 0 : kCorrectedPrior;
	gvg::optimizeLayout(res.graph, layout);
	res.revisits = builder.revisits();
	res.rejectedHypotheses = builder.rejectedTracks();
	res.icpAccepted = icp ? icp->accepted() : 0;
	res.icpRejected = icp ? icp->rejected() : 0;
	res.headingAccepted = wallHeading ? wallHeading->accepted() : 0;
	res.headingRejected = wallHeading ? wallHeading->rejected() : 0;
	topo::TMapRenderData render;
	for (const auto& r : records)
	{
		CPose2D p = r.odometry;
		if (r.anchor >= 0)
			p = CPose2D(res.graph.nodes[r.anchor].mapPose) +
			    (r.odometry - r.anchorFrame);
		res.trajectory.push_back(p.asTPose());
		for (const auto& q : r.points)
		{
			mrpt::math::TPoint2D g;
			p.composePoint(q.x, q.y, g.x, g.y);
			render.scanPoints.push_back(g);
		}
	}
	res.laserUsPerScanMedian = median(laserUs);

	// Outputs.
	if (rawlogOut)
		rawlogOut->finish();
	topo::CTopoMap::fromGraph(res.graph).saveToFile(dir + "map.gvgmap");
	topo::writeMapJson(res.graph, dir + "map.json");
	topo::writeMapGraph(res.graph, dir + "map.graph");
	render.graph = res.graph;
	render.trajectory = res.trajectory;
	render.truthTrajectory = res.truthTrajectory;
	render.title =
	    "gvgmap-build: " + std::filesystem::path(input).filename().string();
	topo::TPngOptions png;
	png.resolution = options.png_resolution;
	topo::writeMapPng(render, dir + "map.png", png);
	topo::writeMap3DScene(render, dir + "map.3Dscene");
	res.wallTimeS = wall.Tac();
	topo::writeTextFileAtomically(
	    dir + "report.json", [&](std::ostream& o) { o << reportToJson(res); });
	return res;
}

std::string reportToJson(const TMapBuildResult& r)
{
	using topo::jsonNumber;
	using topo::jsonQuote;
	size_t junctions = 0, deadEnds = 0;
	for (const auto& n : r.graph.nodes)
	{
		if (n.degree >= 3)
			junctions++;
		if (n.degree == 1)
			deadEnds++;
	}
	std::ostringstream o;
	o << "{\n  \"input\": " << jsonQuote(r.input)
	  << ",\n  \"format\": " << jsonQuote(r.format)
	  << ",\n  \"partial\": " << (r.partial ? "true" : "false")
	  << ",\n  \"error\": " << jsonQuote(r.error)
	  << ",\n  \"objects\": " << r.objects << ",\n  \"scans\": " << r.scans
	  << ",\n  \"empty_scans\": " << r.emptyScans
	  << ",\n  \"nodes\": " << r.graph.nodes.size()
	  << ",\n  \"edges\": " << r.graph.edges.size()
	  << ",\n  \"junctions\": " << junctions
	  << ",\n  \"dead_ends\": " << deadEnds
	  << ",\n  \"revisits\": " << r.revisits
	  << ",\n  \"rejected_hypotheses\": " << r.rejectedHypotheses
	  << ",\n  \"icp_accepted\": " << r.icpAccepted
	  << ",\n  \"icp_rejected\": " << r.icpRejected
	  << ",\n  \"heading_accepted\": " << r.headingAccepted
	  << ",\n  \"heading_rejected\": " << r.headingRejected
	  << ",\n  \"unexplored_exits\": " << r.graph.countUnexploredExits()
	  << ",\n  \"laser_us_per_scan_median\": "
	  << jsonNumber(r.laserUsPerScanMedian) << ",\n  \"local_gvg_fraction\": "
	  << jsonNumber(
	         r.scans ? static_cast<double>(r.localGvgScans) / r.scans : 0.0)
	  << ",\n  \"wall_time_s\": " << jsonNumber(r.wallTimeS)
	  << ",\n  \"warning_count\": " << r.warningCount << ",\n  \"warnings\": [";
	for (size_t i = 0; i < r.warnings.size(); i++)
		o << (i ? ",\n    " : "\n    ") << jsonQuote(r.warnings[i]);
	o << (r.warnings.empty() ? "]" : "\n  ]") << "\n}\n";
	return o.str();
}

}  // namespace gvgmap::mapping
