#include <gvgmap/laser/scanFilter.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/exceptions.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace gvgmap::laser
{
void TScanFilterOptions::loadFromConfigFile(
    const mrpt::config::CConfigFileBase& c, const std::string& s)
{
	MRPT_LOAD_CONFIG_VAR(min_range, double, c, s);
	MRPT_LOAD_CONFIG_VAR(max_range_margin, double, c, s);
	MRPT_LOAD_CONFIG_VAR(max_use_range, double, c, s);
	const std::string zones = c.read_string(s, "exclusion_zones_deg", "");
	std::istringstream is(zones);
	std::vector<double> v;
	for (double a; is >> a;)
		v.push_back(a);
	ASSERTMSG_(
	    v.size() % 2 == 0,
	    "exclusion_zones_deg needs pairs of angles (min max ...)");
	exclusion_zones.clear();
	for (size_t i = 0; i < v.size(); i += 2)
		exclusion_zones.emplace_back(v[i] * M_PI / 180, v[i + 1] * M_PI / 180);
	ASSERT_GE_(min_range, 0.0);
	ASSERT_GE_(max_range_margin, 0.0);
}

void TScanFilterOptions::saveToConfigFile(
    mrpt::config::CConfigFileBase& c, const std::string& s) const
{
	MRPT_SAVE_CONFIG_VAR_COMMENT(min_range, "[m] shorter returns are invalid");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    max_range_margin, "[m] returns this close to maxRange are no-echo");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    max_use_range, "[m] drop returns beyond this (0: off)");
	std::ostringstream os;
	for (const auto& z : exclusion_zones)
		os << z.first * 180 / M_PI << " " << z.second * 180 / M_PI << " ";
	c.write(
	    s, "exclusion_zones_deg", os.str(), 30, 30,
	    "sensor-frame bearing intervals [deg] to ignore (pairs)");
}

TFilteredScan filterScan(
    const mrpt::obs::CObservation2DRangeScan& scan,
    const TScanFilterOptions& opts)
{
	TFilteredScan out;
	const size_t n = scan.getScanSize();
	out.numBeams = n;
	out.maxRange = scan.maxRange;
	out.aperture = scan.aperture;
	const auto& sp = scan.sensorPose;
	out.sensorX = sp.x();
	out.sensorY = sp.y();
	double maxR = scan.maxRange - opts.max_range_margin;
	if (opts.max_use_range > 0)
		maxR = std::min(maxR, opts.max_use_range);
	out.points.reserve(n);
	out.freeRange.assign(n, 0.0f);
	auto bearingOf = [&](size_t i)
	{
		double gx, gy, gz;
		const double a = scan.getScanAngle(i);
		sp.composePoint(std::cos(a), std::sin(a), 0.0, gx, gy, gz);
		return std::atan2(gy - out.sensorY, gx - out.sensorX);
	};
	if (n >= 2)
	{
		out.firstBeamBearing = bearingOf(0);
		out.beamStep =
		    std::remainder(bearingOf(1) - out.firstBeamBearing, 2 * M_PI);
	}
	for (size_t i = 0; i < n; i++)
	{
		const double r = scan.getScanRange(i);
		const double a = scan.getScanAngle(i);
		bool excluded = false;
		for (const auto& z : opts.exclusion_zones)
			if (a >= z.first && a <= z.second)
				excluded = true;
		const bool ok = !excluded && scan.getScanRangeValidity(i) &&
		                std::isfinite(r) && r > opts.min_range && r < maxR;
		if (!ok)
		{
			// No echo (max range / +inf): free as far as the sensor sees.
			if (!excluded && (r >= maxR || (std::isinf(r) && r > 0)))
				out.freeRange[i] = static_cast<float>(maxR);
			out.numInvalid++;
			continue;
		}
		out.freeRange[i] = static_cast<float>(r);
		// Full 3D sensor pose: handles upside-down (roll = pi) mountings.
		double gx, gy, gz;
		sp.composePoint(r * std::cos(a), r * std::sin(a), 0.0, gx, gy, gz);
		TScanPoint p;
		p.x = gx;
		p.y = gy;
		p.range = r;
		p.beam = static_cast<int>(i);
		p.angle = std::atan2(gy - out.sensorY, gx - out.sensorX);
		out.points.push_back(p);
	}
	// Beam order -> increasing bearing (rightToLeft=false or an upside-down
	// sensor reverse it). Bearings are monotonic for apertures < 360 deg
	// once unwrapped around the sensor's forward direction.
	const double fwd = sp.yaw();
	auto rel = [&](const TScanPoint& p)
	{ return std::remainder(p.angle - fwd, 2 * M_PI); };
	if (out.points.size() >= 2 &&
	    rel(out.points.front()) > rel(out.points.back()))
		std::reverse(out.points.begin(), out.points.end());
	return out;
}

}  // namespace gvgmap::laser
