#include <gvgmap/mapping/CScanProcessor.h>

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
	out.localGvg =
	    gvg::computeLocalGvg(out.scan, out.segmentation, m_opts.localGvg);
}

}  // namespace gvgmap::mapping
