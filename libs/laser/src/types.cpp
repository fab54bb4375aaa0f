#include <gvgmap/laser/types.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace gvgmap::laser
{
const char* toString(TEndpointType t)
{
	switch (t)
	{
		case TEndpointType::Real:
			return "real";
		case TEndpointType::Occluded:
			return "occluded";
		case TEndpointType::Open:
			return "open";
	}
	return "?";
}

const char* toString(TWallEventKind k)
{
	return k == TWallEventKind::Discontinuity ? "discontinuity" : "end";
}

namespace
{
constexpr std::array<const char*, 12> kTypeNames = {
    "unknown",        "straight",           "turn_left",
    "turn_right",     "t_junction_left",    "t_junction_right",
    "t_junction_end", "crossing",           "open_space",
    "dead_end",       "obstacle_avoidable", "obstacle_blocking"};
}

const char* toString(TMeetPointType t)
{
	const auto i = static_cast<size_t>(t);
	return i < kTypeNames.size() ? kTypeNames[i] : "unknown";
}

TMeetPointType meetPointTypeFromString(const std::string& s)
{
	for (size_t i = 0; i < kTypeNames.size(); i++)
		if (s == kTypeNames[i])
			return static_cast<TMeetPointType>(i);
	return TMeetPointType::Unknown;
}

double TFilteredScan::freeRangeAt(double a) const
{
	if (freeRange.empty() || beamStep == 0)
		return 0;
	double f = std::remainder(a - firstBeamBearing, 2 * M_PI) / beamStep;
	const double n = static_cast<double>(freeRange.size());
	// remainder() gives half a turn either side of beam 0.
	if (f < -0.5)
		f += beamsPerTurnIfWide();
	if (f < -0.5 || f > n - 0.5)
		return 0;
	const long i0 =
	    std::clamp(static_cast<long>(std::floor(f)), 0L, long(n) - 1);
	const long i1 = std::clamp(i0 + 1, 0L, long(n) - 1);
	return std::min(freeRange[i0], freeRange[i1]);
}

double TFilteredScan::beamsPerTurnIfWide() const
{
	if (beamStep == 0)
		return 0;
	const double n = static_cast<double>(freeRange.size());
	return (n - 1.5) * std::abs(beamStep) > M_PI ? 2 * M_PI / std::abs(beamStep)
	                                             : 0;
}

mrpt::math::TPoint2D TLineSegment::direction() const
{
	const double n = length();
	if (n <= 0)
		return {-std::sin(theta), std::cos(theta)};
	return (p1 - p0) * (1.0 / n);
}

double TLineSegment::signedDistance(const mrpt::math::TPoint2D& p) const
{
	return p.x * std::cos(theta) + p.y * std::sin(theta) - rho;
}

double TLineSegment::distanceTo(const mrpt::math::TPoint2D& p) const
{
	const auto d = p1 - p0;
	const double L2 = d.sqrNorm();
	double t = L2 > 0 ? ((p - p0).x * d.x + (p - p0).y * d.y) / L2 : 0;
	t = std::min(1.0, std::max(0.0, t));
	return (p - (p0 + d * t)).norm();
}
}  // namespace gvgmap::laser
