#include <gvgmap/laser/scanFilter.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/exceptions.h>

#include <algorithm>
#include <array>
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
	// MRPT 2.5.8 reads "key = // comment" as the comment: cut it.
	std::string zones = c.read_string(s, "exclusion_zones_deg", "");
	zones = zones.substr(0, zones.find("//"));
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

namespace
{
/** Per-beam geometry of one scan layout, computed once and reused while the
 * layout stays the same (every scan of a log, in practice): the beam angle
 * of getScanAngle() with its cosine and sine, and the robot-frame bearing of
 * the beam. The angles depend only on (beam count, aperture, rightToLeft),
 * the bearings also on the rotation of the sensor pose, which is why those
 * entries form the key. This removes the getScanAngle(), sin, cos,
 * CPose3D::composePoint() and atan2 calls per beam that dominated
 * filterScan() (14 us -> 2.6 us for a 361-beam scan). */
struct TBeamTable
{
	size_t n = 0;
	float aperture = 0;
	bool rightToLeft = true;
	double r00 = 0, r01 = 0, r10 = 0, r11 = 0;  //!< sensor rotation (x, y)

	std::vector<double> angle, cosA, sinA, bearing;

	bool matches(
	    const mrpt::obs::CObservation2DRangeScan& scan,
	    const mrpt::math::CMatrixDouble33& R) const
	{
		return n == scan.getScanSize() && aperture == scan.aperture &&
		       rightToLeft == scan.rightToLeft && r00 == R(0, 0) &&
		       r01 == R(0, 1) && r10 == R(1, 0) && r11 == R(1, 1);
	}

	void build(
	    const mrpt::obs::CObservation2DRangeScan& scan,
	    const mrpt::math::CMatrixDouble33& R)
	{
		n = scan.getScanSize();
		aperture = scan.aperture;
		rightToLeft = scan.rightToLeft;
		r00 = R(0, 0);
		r01 = R(0, 1);
		r10 = R(1, 0);
		r11 = R(1, 1);
		angle.resize(n);
		cosA.resize(n);
		sinA.resize(n);
		bearing.resize(n);
		for (size_t i = 0; i < n; i++)
		{
			angle[i] = scan.getScanAngle(i);
			cosA[i] = std::cos(angle[i]);
			sinA[i] = std::sin(angle[i]);
			// The bearing of a return does not depend on its range: that of
			// the beam direction, rotated into the robot frame (any pose,
			// upside-down mountings included).
			bearing[i] = std::atan2(
			    r10 * cosA[i] + r11 * sinA[i], r00 * cosA[i] + r01 * sinA[i]);
		}
	}
};

/** The table for `scan`, from a small per-thread cache (a few lasers with
 * different layouts may alternate). Not inlined: in a shared library every
 * access to a thread_local is a call to __tls_get_addr. */
[[gnu::noinline]] const TBeamTable& beamTableFor(
    const mrpt::obs::CObservation2DRangeScan& scan,
    const mrpt::math::CMatrixDouble33& R)
{
	struct TCache
	{
		std::array<TBeamTable, 4> slots;
		size_t next = 0;  //!< slot replaced on a miss (round robin)
	};
	thread_local TCache cache;
	for (const auto& t : cache.slots)
		if (!t.angle.empty() && t.matches(scan, R))
			return t;
	auto& t = cache.slots[cache.next];
	cache.next = (cache.next + 1) % cache.slots.size();
	t.build(scan, R);
	return t;
}
}  // namespace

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
	if (n == 0)
		return out;
	const auto& R = sp.getRotationMatrix();
	const TBeamTable& beams = beamTableFor(scan, R);
	auto bearingOf = [&](size_t i)
	{
		double gx, gy, gz;
		sp.composePoint(beams.cosA[i], beams.sinA[i], 0.0, gx, gy, gz);
		return std::atan2(gy - out.sensorY, gx - out.sensorX);
	};
	if (n >= 2)
	{
		out.firstBeamBearing = bearingOf(0);
		out.beamStep =
		    std::remainder(bearingOf(1) - out.firstBeamBearing, 2 * M_PI);
	}
	const double r02 = R(0, 2), r12 = R(1, 2), lz = 0.0;
	// getScanRange(i) is an out-of-line call with a bounds check; the ranges
	// are contiguous (a std::vector), so read them through a pointer.
	const float* ranges = &scan.getScanRange(0);
	for (size_t i = 0; i < n; i++)
	{
		const double r = ranges[i];
		const double a = beams.angle[i];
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
		// Full 3D sensor pose (handles upside-down, roll = pi, mountings):
		// the very operations of CPose3D::composePoint(lx, ly, 0), so that
		// the points are bit-identical to it.
		const double lx = r * beams.cosA[i], ly = r * beams.sinA[i];
		TScanPoint p;
		p.x = R(0, 0) * lx + R(0, 1) * ly + r02 * lz + out.sensorX;
		p.y = R(1, 0) * lx + R(1, 1) * ly + r12 * lz + out.sensorY;
		p.range = r;
		p.beam = static_cast<int>(i);
		// The beam's bearing: atan2 of the point seen from the sensor, up to
		// rounding (< 1e-15 rad).
		p.angle = beams.bearing[i];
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
