/* gvgmap: the per-scan laser front-end of section 2, in order:
 * filter -> segment -> track wall1/wall2 (predict with odometry, correct
 * with the scan) -> events -> meet-point hypotheses -> local GVG (the
 * equidistant-to-three points that confirm them). One object per laser. */
#pragma once

#include <gvgmap/gvg/localGvg.h>
#include <gvgmap/laser/CWallTracker.h>
#include <gvgmap/laser/events.h>
#include <gvgmap/laser/hypotheses.h>
#include <gvgmap/laser/scanFilter.h>
#include <gvgmap/laser/segmentation.h>

namespace gvgmap::mapping
{
struct TScanProcessorOptions
{
	laser::TScanFilterOptions filter;
	laser::TSegmentationOptions segmentation;
	laser::CWallTracker::TOptions walls;
	laser::TEventOptions events;
	laser::THypothesisOptions hypotheses;
	gvg::TLocalGvgOptions localGvg;

	/** Sections: [scan_filter] [segmentation] [wall_tracker] [events]
	 * [hypotheses] [local_gvg]. */
	void loadFromConfigFile(const mrpt::config::CConfigFileBase& c);
	void saveToConfigFile(mrpt::config::CConfigFileBase& c) const;
};

struct TScanResult
{
	laser::TFilteredScan scan;
	laser::TSegmentation segmentation;
	laser::TScanFeatures features;  //!< segments, corridor, events, hypotheses
	gvg::TLocalGvg localGvg;
};

class CScanProcessor
{
public:
	explicit CScanProcessor(const TScanProcessorOptions& o)
	    : m_opts(o), m_tracker(o.walls)
	{
	}
	/** Processes one scan; odometryIncrement = robot motion since the
	 * previous scan (in the previous robot frame). */
	void process(
	    const mrpt::obs::CObservation2DRangeScan& scan,
	    const mrpt::poses::CPose2D& odometryIncrement, TScanResult& out);
	void reset() { m_tracker.reset(); }

private:
	TScanProcessorOptions m_opts;
	laser::CWallTracker m_tracker;
};

}  // namespace gvgmap::mapping
