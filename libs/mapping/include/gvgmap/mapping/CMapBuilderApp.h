/* gvgmap: the gvgmap-build job as a library class (MRPT habit: thin mains,
 * logic in a class whose results are public members).
 * Reads a rawlog (both layouts) or a CARMEN log, runs the per-scan laser
 * front-end and the incremental GVG builder, optimises the node layout, and
 * writes into the output folder (every file atomically: tmp + rename):
 *   map.gvgmap       CTopoMap, gz CArchive (the map for other gvgmap tools)
 *   map.json         nodes/edges for scripts (schema in README)
 *   map.graph        MRPT CNetworkOfPoses2D text (graph-slam --2d --view)
 *   map.3Dscene      SceneViewer3D scene: scans, path, nodes, edges
 *   map.png          top view
 *   annotated.rawlog the input plus the plugin observations, same layout
 *   report.json      counts, warnings, timing, partial flag
 * Damage in the input stops the reading with a one-line error; everything
 * read before it is still processed and written (report: partial = true). */
#pragma once

#include <gvgmap/gvg/CGvgBuilder.h>
#include <gvgmap/gvg/layout.h>
#include <gvgmap/gvg/openSpaces.h>
#include <gvgmap/mapping/CIcpOdometry.h>
#include <gvgmap/mapping/CScanProcessor.h>
#include <gvgmap/topo/render.h>

#include <gvgmap/laser/CWallHeading.h>
#include <atomic>
#include <string>
#include <vector>

namespace gvgmap::mapping
{
struct TMapBuildOptions
{
	TScanProcessorOptions scans;
	CIcpOdometry::TOptions icp;  //!< section [icp_odometry]
	/** section [heading_correction]: the odometry heading (after ICP)
	 * corrected with the walls' directions (laser/CWallHeading.h), as the
	 * explorer does on-line; inputs with corrected poses are left as they
	 * are unless `heading_on_corrected_inputs` */
	laser::TWallHeadingOptions heading;
	bool heading_on_corrected_inputs = false;
	gvg::TGvgBuilderOptions builder;  //!< section [gvg_builder]
	/** section [layout]; prior_sigma < 0 (the default) is "auto": 0.3 m
	 * when the input carries corrected poses (CARMEN *-corrected logs:
	 * the odometry is already right, the edges alone bend it), off for
	 * raw odometry; each part of the map anchored at its first junction
	 * (anchor_at_junction: the first node may be a dead end) */
	gvg::TLayoutOptions layout = []
	{
		gvg::TLayoutOptions o;
		o.prior_sigma = -1;
		o.anchor_at_junction = true;
		return o;
	}();
	gvg::TOpenSpaceOptions openSpaces;  //!< section [open_spaces]
	// Section [output]:
	/** label of the laser to map with; empty = the first 2D scan seen */
	std::string laser_label;
	uint32_t render_every_n_scans = 2;   //!< scans drawn in map.png/3Dscene
	uint32_t render_every_n_points = 2;  //!< points drawn per drawn scan
	double png_resolution = 0.05;        //!< [m/px] of map.png
	bool write_annotated_rawlog = true;

	void loadFromConfigFile(const mrpt::config::CConfigFileBase& c);
	void saveToConfigFile(mrpt::config::CConfigFileBase& c) const;
};

struct TMapBuildResult
{
	gvg::TGvgGraph graph;
	std::string input, format;
	size_t scans = 0;    //!< scans mapped
	size_t objects = 0;  //!< input items read
	size_t emptyScans = 0;
	std::vector<std::string> warnings;
	size_t warningCount = 0;
	bool partial = false;
	std::string error;
	double laserUsPerScanMedian = 0;  //!< front-end + GVG update [us]
	size_t localGvgScans = 0;         //!< scans whose local GVG was computed
	double wallTimeS = 0;
	size_t revisits = 0, rejectedHypotheses = 0;
	size_t icpAccepted = 0, icpRejected = 0;
	/** wall heading checks that corrected the heading / were rejected */
	size_t headingAccepted = 0, headingRejected = 0;
	std::vector<mrpt::math::TPose2D> trajectory;       //!< map frame
	std::vector<mrpt::math::TPose2D> truthTrajectory;  //!< when known
};

class CMapBuilderApp
{
public:
	TMapBuildOptions options;
	bool quiet = false;
	/** Set from a signal handler to stop reading (outputs still written). */
	static std::atomic<bool> interruptRequested;

	/** Runs the whole job. Throws std::runtime_error (one line) when the
	 * input cannot be opened or the outputs cannot be written. */
	TMapBuildResult run(const std::string& input, const std::string& outDir);
};

/** report.json content of a result. */
std::string reportToJson(const TMapBuildResult& r);

}  // namespace gvgmap::mapping
