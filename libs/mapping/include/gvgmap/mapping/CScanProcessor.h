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

#include <optional>

namespace gvgmap::mapping
{
struct TScanProcessorOptions
{
	laser::TScanFilterOptions filter;
	laser::TSegmentationOptions segmentation;
	laser::CWallTracker::TOptions walls;
	laser::TEventOptions events;
	laser::THypothesisOptions hypotheses;
	/** Obstacles up to 6 m (max_range; the explorer keeps 8 m): gvgmap-build
	 * uses the meet-points within 4 m of the robot ([gvg_builder]
	 * max_observation_range), and a Voronoi vertex there with a clearance
	 * below 2 m (open_space_clearance) depends only on obstacles within
	 * 6 m. The farther ones cost ~40 % of the local GVG on SENA's hall. */
	gvg::TLocalGvgOptions localGvg = buildLocalGvgDefaults();
	static gvg::TLocalGvgOptions buildLocalGvgDefaults()
	{
		gvg::TLocalGvgOptions o;
		o.max_range = 6.0;
		return o;
	}
	/** [m] and [deg], section [local_gvg] keys min_travel / min_rotation_deg:
	 * the local GVG is recomputed once the robot has moved this much since
	 * the last computation (a fast laser sees the same place many times);
	 * 0 = every scan. */
	double local_gvg_min_travel = 0.1;
	double local_gvg_min_rotation_deg = 5;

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
	bool localGvgComputed = false;  //!< false: skipped, robot barely moved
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
	void reset()
	{
		m_tracker.reset();
		m_sinceGvg.reset();
	}

private:
	TScanProcessorOptions m_opts;
	laser::CWallTracker m_tracker;
	std::optional<mrpt::poses::CPose2D> m_sinceGvg;  // motion since last GVG
};

}  // namespace gvgmap::mapping
