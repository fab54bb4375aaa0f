#include <gvgmap/mapping/CScanProcessor.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/exceptions.h>

#include <cmath>

namespace gvgmap::mapping
{
void TScanProcessorOptions::loadFromConfigFile(
    const mrpt::config::CConfigFileBase& c)
{
	filter.loadFromConfigFile(c, "scan_filter");
	segmentation.loadFromConfigFile(c, "segmentation");
	walls.loadFromConfigFile(c, "wall_tracker");
	events.loadFromConfigFile(c, "events");
	hypotheses.loadFromConfigFile(c, "hypotheses");
	localGvg.loadFromConfigFile(c, "local_gvg");
	const std::string s = "local_gvg";
	local_gvg_min_travel = c.read_double(s, "min_travel", local_gvg_min_travel);
	local_gvg_min_rotation_deg =
	    c.read_double(s, "min_rotation_deg", local_gvg_min_rotation_deg);
	ASSERT_GE_(local_gvg_min_travel, 0.0);
	ASSERT_GE_(local_gvg_min_rotation_deg, 0.0);
}

void TScanProcessorOptions::saveToConfigFile(
    mrpt::config::CConfigFileBase& c) const
{
	filter.saveToConfigFile(c, "scan_filter");
	segmentation.saveToConfigFile(c, "segmentation");
	walls.saveToConfigFile(c, "wall_tracker");
	events.saveToConfigFile(c, "events");
	hypotheses.saveToConfigFile(c, "hypotheses");
	localGvg.saveToConfigFile(c, "local_gvg");
	c.write(
	    "local_gvg", "min_travel", local_gvg_min_travel, 30, 30,
	    "[m] recompute the local GVG after this much travel (0: every scan)");
	c.write(
	    "local_gvg", "min_rotation_deg", local_gvg_min_rotation_deg, 30, 30,
	    "[deg] ... or this much rotation");
}

void CScanProcessor::process(
    const mrpt::obs::CObservation2DRangeScan& scan,
    const mrpt::poses::CPose2D& odometryIncrement, TScanResult& out)
{
	out.scan = laser::filterScan(scan, m_opts.filter);
	out.segmentation = laser::segmentScan(out.scan, m_opts.segmentation);
	const auto& segs = out.segmentation.segments;
	m_tracker.predict(odometryIncrement);
	m_tracker.update(segs);
	out.features.segments = segs;
	out.features.corridor = m_tracker.estimate();
	out.features.events =
	    laser::detectWallEvents(segs, out.features.corridor, m_opts.events);
	out.features.hypotheses = laser::generateHypotheses(
	    segs, out.features.corridor, out.features.events, m_opts.hypotheses);
	// The confirmation step needs new views, not the same one again.
	if (m_sinceGvg)
		*m_sinceGvg = *m_sinceGvg + odometryIncrement;
	out.localGvgComputed = !m_sinceGvg ||
	                       m_sinceGvg->norm() >= m_opts.local_gvg_min_travel ||
	                       std::abs(m_sinceGvg->phi()) >=
	                           m_opts.local_gvg_min_rotation_deg * M_PI / 180;
	if (!out.localGvgComputed)
	{
		out.localGvg = gvg::TLocalGvg();
		return;
	}
	m_sinceGvg = mrpt::poses::CPose2D();
	out.localGvg =
	    gvg::computeLocalGvg(out.scan, out.segmentation, m_opts.localGvg);
}

}  // namespace gvgmap::mapping
