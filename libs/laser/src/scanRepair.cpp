#include <gvgmap/laser/scanRepair.h>
#include <mrpt/core/format.h>

#include <cmath>

namespace gvgmap::laser
{
namespace
{
std::string headerProblem(const mrpt::obs::CObservation2DRangeScan& s)
{
	if (!std::isfinite(s.maxRange) || !(s.maxRange > 0) ||
	    s.maxRange > kMaxSensorRange_m)
		return mrpt::format("impossible maxRange %g m", s.maxRange);
	if (!std::isfinite(s.aperture) || !(s.aperture > 0) ||
	    s.aperture > 2 * M_PI * (1 + 1e-6))
		return mrpt::format("impossible aperture %g rad", s.aperture);
	const auto& p = s.sensorPose;
	for (double v : {p.x(), p.y(), p.z(), p.yaw(), p.pitch(), p.roll()})
		if (!std::isfinite(v))
			return "sensorPose not finite";
	if (std::abs(p.x()) > kMaxSensorOffset_m ||
	    std::abs(p.y()) > kMaxSensorOffset_m ||
	    std::abs(p.z()) > kMaxSensorOffset_m)
		return mrpt::format(
		    "sensorPose (%g, %g, %g) m from the robot", p.x(), p.y(), p.z());
	return {};
}
}  // namespace

TScanRepair repairScan(mrpt::obs::CObservation2DRangeScan& scan)
{
	TScanRepair r;
	r.unusable = headerProblem(scan);
	if (!r.unusable.empty())
		return r;
	// Drivers write "no echo" a little beyond maxRange (SENA's SICK: 81.9 m
	// for 80 m, flagged invalid); MRPT's grids still use those values.
	const double limit = scan.maxRange * kRangeSlack + 1.0;
	for (size_t i = 0; i < scan.getScanSize(); i++)
	{
		const float range = scan.getScanRange(i);
		const bool finite = std::isfinite(range);
		if (finite && range >= 0 && range <= limit)
			continue;
		// NaN / inf: "no echo" in some drivers, made invalid, not counted.
		if (finite && scan.getScanRangeValidity(i))
			r.impossibleRanges++;
		scan.setScanRange(i, scan.maxRange);  // the usual "no echo"
		scan.setScanRangeValidity(i, false);
	}
	return r;
}

}  // namespace gvgmap::laser
