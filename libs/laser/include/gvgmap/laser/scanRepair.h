/* gvgmap: checks of a laser scan as read from a file, before anything uses
 * it. A corrupt rawlog can hold ranges of 1e30 or -4e20 marked valid, which
 * make MRPT 2.5.8's COccupancyGridMap2D::insertObservation abort or crash
 * (resizeGrid), and a header (maxRange, aperture, sensorPose) no sensor
 * has. The scan filter would drop such returns, but the raw scan also goes
 * to MRPT (ICP, the seen-space grid, the reference grid). */
#pragma once

#include <mrpt/obs/CObservation2DRangeScan.h>

#include <cstddef>
#include <string>

namespace gvgmap::laser
{
/** What repairScan() found. */
struct TScanRepair
{
	/** Non-empty: why the scan cannot be used at all (its header is
	 * impossible); the scan is left as it was. */
	std::string unusable;
	/** Returns marked valid whose range is negative or beyond
	 * maxRange x kRangeSlack + 1 m: corrupt, now invalid "no echo" returns
	 * (range = maxRange). */
	size_t impossibleRanges = 0;
};

/** Largest sensor offset from the robot accepted in sensorPose [m]. */
constexpr double kMaxSensorOffset_m = 100;
/** Largest maxRange accepted [m]. */
constexpr double kMaxSensorRange_m = 1000;
/** A range is possible up to maxRange x this + 1 m. */
constexpr double kRangeSlack = 1.1;

/** Checks the header of `scan` (finite maxRange in (0, 1000] m, aperture in
 * (0, 2 pi], finite sensorPose within 100 m of the robot) and makes every
 * impossible or non-finite range an invalid one at maxRange (also those
 * already flagged invalid: MRPT's grids still read their values). NaN and
 * inf are not counted: drivers write them for "no echo", and the scan
 * filter ignored them anyway. */
TScanRepair repairScan(mrpt::obs::CObservation2DRangeScan& scan);

}  // namespace gvgmap::laser
