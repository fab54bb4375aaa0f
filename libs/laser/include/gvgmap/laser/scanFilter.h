/* gvgmap: laser scan pre-filtering (first step of section 2: "filtered and
 * segmented range data").
 * - drops NaN/inf/<= min range/flagged-invalid returns and max-range returns;
 * - drops beams inside configured angular exclusion zones (robot parts);
 * - applies the scan's full 3D sensorPose and orders the returns by
 *   increasing bearing, so both rightToLeft orders, any aperture and any beam
 *   count (SICK 180 x 361, Hokuyo 240-270 x 683-1081) look the same downstream.
 */
#pragma once

#include <gvgmap/laser/types.h>
#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/obs/CObservation2DRangeScan.h>

#include <utility>
#include <vector>

namespace gvgmap::laser
{
struct TScanFilterOptions : public mrpt::config::CLoadableOptions
{
	double min_range =
	    0.05;  //!< [m] shorter returns are invalid (default 0.05)
	/** [m] returns within this margin of the sensor's maxRange are max-range
	 * ("no echo") returns and dropped (default 0.05) */
	double max_range_margin = 0.05;
	/** [m] if > 0, returns beyond this are dropped too (default 0: off) */
	double max_use_range = 0;
	/** Angular exclusion zones in the sensor frame [rad] (min,max), loaded
	 * from `exclusion_zones_deg = a0 a1 a2 a3 ...` (pairs, degrees). */
	std::vector<std::pair<double, double>> exclusion_zones;

	void loadFromConfigFile(
	    const mrpt::config::CConfigFileBase& c,
	    const std::string& section) override;
	void saveToConfigFile(
	    mrpt::config::CConfigFileBase& c,
	    const std::string& section) const override;
};

/** Valid returns of `scan` in the robot frame, ordered by bearing. */
TFilteredScan filterScan(
    const mrpt::obs::CObservation2DRangeScan& scan,
    const TScanFilterOptions& opts);

}  // namespace gvgmap::laser
