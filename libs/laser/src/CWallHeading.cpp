#include <gvgmap/laser/CWallHeading.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/exceptions.h>
#include <mrpt/math/wrap2pi.h>

#include <algorithm>
#include <cmath>

namespace gvgmap::laser
{
using mrpt::math::TPoint2D;
using mrpt::poses::CPose2D;

void TWallHeadingOptions::loadFromConfigFile(
    const mrpt::config::CConfigFileBase& c, const std::string& s)
{
	MRPT_LOAD_CONFIG_VAR(enabled, bool, c, s);
	MRPT_LOAD_CONFIG_VAR(check_distance, double, c, s);
	MRPT_LOAD_CONFIG_VAR(check_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(min_wall_length, double, c, s);
	MRPT_LOAD_CONFIG_VAR(max_angle_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(max_offset, double, c, s);
	MRPT_LOAD_CONFIG_VAR(min_matched_length, double, c, s);
	MRPT_LOAD_CONFIG_VAR(map_radius, double, c, s);
	MRPT_LOAD_CONFIG_VAR(max_correction_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(wall_sigma_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(manhattan_tolerance_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(manhattan_axis_length, double, c, s);
	MRPT_LOAD_CONFIG_VAR(manhattan_axis_share, double, c, s);
	MRPT_LOAD_CONFIG_VAR(odometry_rotation_noise, double, c, s);
	MRPT_LOAD_CONFIG_VAR(odometry_heading_noise_deg, double, c, s);
	ASSERT_GT_(check_distance, 0.0);
	ASSERT_GT_(check_deg, 0.0);
	ASSERT_GT_(max_angle_deg, 0.0);
	ASSERT_GT_(max_offset, 0.0);
	ASSERT_GT_(map_radius, 0.0);
}

void TWallHeadingOptions::saveToConfigFile(
    mrpt::config::CConfigFileBase& c, const std::string& s) const
{
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    enabled, "correct the odometry heading with the walls' directions");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    check_distance, "[m] heading checked against the walls this often");
	MRPT_SAVE_CONFIG_VAR_COMMENT(check_deg, "[deg] ... or after this rotation");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    min_wall_length, "[m] shorter segments are not used");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    max_angle_deg, "[deg] walls paired within this direction ...");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    max_offset, "[m] ... and this distance between their lines");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    min_matched_length, "[m] of paired walls needed for a correction");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    map_radius, "[m] walls farther from the robot are forgotten");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    max_correction_deg, "[deg] larger corrections at a check are rejected");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    wall_sigma_deg, "[deg] error of a wall direction beyond its fit");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    manhattan_tolerance_deg,
	    "[deg] walls this near the building's axes give the heading (0: off)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    manhattan_axis_length,
	    "[m] of walls seen before the building's axis is chosen");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    manhattan_axis_share,
	    "share of them within 1 deg of their mode for it to be the axis");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    odometry_rotation_noise,
	    "[rad/rad] odometry heading error per rotation (1 sigma)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    odometry_heading_noise_deg,
	    "[deg/m] odometry heading error per metre (1 sigma)");
}

namespace
{
const double kThetaFloor2 = std::pow(mrpt::DEG2RAD(0.05), 2);

// The fitted line's direction (the end points lie on it).
double direction(const TLineSegment& s)
{
	return s.theta + M_PI / 2;
}

TLineSegment transformed(const TLineSegment& s, const CPose2D& p)
{
	TLineSegment t = s;
	p.composePoint(s.p0.x, s.p0.y, t.p0.x, t.p0.y);
	p.composePoint(s.p1.x, s.p1.y, t.p1.x, t.p1.y);
	t.theta = mrpt::math::wrapToPi(s.theta + p.phi());
	return t;
}
}  // namespace

std::vector<int> pairWalls(
    const std::vector<TLineSegment>& mapWalls,
    const std::vector<TLineSegment>& walls, const CPose2D& pose,
    const TWallHeadingOptions& o, std::optional<double>& heading,
    double* variance)
{
	heading.reset();
	std::vector<int> pairs(walls.size(), -1);
	double delta = 0;
	// Two rounds: the pairs again after the first correction.
	for (int round = 0; round < 2; round++)
	{
		const CPose2D g(pose.x(), pose.y(), pose.phi() + delta);
		double sum = 0, weight = 0, matched = 0;
		for (size_t i = 0; i < walls.size(); i++)
		{
			const TLineSegment w = transformed(walls[i], g);
			const TPoint2D mid = (w.p0 + w.p1) * 0.5;
			pairs[i] = -1;
			for (size_t j = 0; j < mapWalls.size(); j++)
			{
				const auto& k = mapWalls[j];
				const double d = wrapHalfPi(direction(k) - direction(w));
				if (std::abs(d) > mrpt::DEG2RAD(o.max_angle_deg))
					continue;
				// The midpoint near the map wall's line, within its extent
				// plus a margin (the ends move with what is in view).
				const double len = k.length();
				const TPoint2D u = (k.p1 - k.p0) * (1.0 / len);
				const TPoint2D r = mid - k.p0;
				const double along = r.x * u.x + r.y * u.y;
				const double across = std::abs(r.x * u.y - r.y * u.x);
				if (across > o.max_offset || along < -0.5 || along > len + 0.5)
					continue;
				// Inverse-variance weights: a ragged wall's direction is
				// worth less than that of a straight one of the same length.
				const double wgt =
				    1.0 / (w.cov(0, 0) + k.cov(0, 0) + kThetaFloor2);
				sum += wgt * d;
				weight += wgt;
				matched += std::min(w.length(), len);
				pairs[i] = static_cast<int>(j);
				break;
			}
		}
		if (matched < o.min_matched_length)
			return pairs;
		delta += sum / weight;
		if (variance)
			*variance = 1.0 / weight;
	}
	if (std::abs(delta) > mrpt::DEG2RAD(o.max_correction_deg))
		return pairs;  // more than the odometry can drift between checks
	heading = delta;
	return pairs;
}

std::optional<std::pair<double, double>> axisHeading(
    const std::vector<TLineSegment>& walls, const CPose2D& pose, double axis,
    const TWallHeadingOptions& o)
{
	double sum = 0, weight = 0, length = 0;
	for (const auto& w : walls)
	{
		// Direction modulo 90 deg from the axis.
		const double rel = direction(w) + pose.phi() - axis;
		const double off = rel - M_PI / 2 * std::round(rel / (M_PI / 2));
		if (std::abs(off) > mrpt::DEG2RAD(o.manhattan_tolerance_deg))
			continue;
		const double wgt = 1.0 / (w.cov(0, 0) + kThetaFloor2);
		sum -= wgt * off;
		weight += wgt;
		length += w.length();
	}
	if (length < o.min_matched_length)
		return std::nullopt;
	return std::make_pair(sum / weight, 1.0 / weight);
}

void TAxisVotes::add(const std::vector<TLineSegment>& walls, double phi)
{
	const double binWidth = M_PI / 2 / kBins;
	for (const auto& w : walls)
	{
		// Direction modulo 90 deg, in [0, pi/2).
		double a = std::fmod(direction(w) + phi, M_PI / 2);
		if (a < 0)
			a += M_PI / 2;
		const int bin = std::min(kBins - 1, static_cast<int>(a / binWidth));
		const double wgt = 1.0 / (w.cov(0, 0) + kThetaFloor2);
		length[bin] += w.length();
		weight[bin] += wgt;
		weighted[bin] += wgt * (a - (bin + 0.5) * binWidth);
		total += w.length();
	}
}

std::optional<double> TAxisVotes::axis(double minLength, double minShare) const
{
	if (total < minLength || total <= 0)
		return std::nullopt;
	const double binWidth = M_PI / 2 / kBins;
	const int half = 2;  // +-1 deg
	int best = -1;
	double bestLength = 0;
	for (int i = 0; i < kBins; i++)
	{
		double l = 0;
		for (int k = -half; k <= half; k++)
			l += length[(i + k + kBins) % kBins];
		if (l > bestLength)
		{
			bestLength = l;
			best = i;
		}
	}
	if (bestLength < minShare * total)
		return std::nullopt;
	// The weighted mean of the directions near the mode (offsets unwrapped
	// across the 0 / 90 deg seam).
	double sum = 0, wsum = 0;
	for (int k = -half; k <= half; k++)
	{
		const int i = (best + k + kBins) % kBins;
		sum += weighted[i] + weight[i] * (best + k + 0.5) * binWidth;
		wsum += weight[i];
	}
	if (wsum <= 0)
		return std::nullopt;
	double a = sum / wsum;
	// Into (-pi/4, pi/4].
	a = std::fmod(a, M_PI / 2);
	if (a < 0)
		a += M_PI / 2;
	if (a > M_PI / 4)
		a -= M_PI / 2;
	return a;
}

mrpt::math::TPose2D CWallHeading::update(
    const mrpt::obs::CObservation2DRangeScan& scan,
    const mrpt::math::TPose2D& odometry)
{
	const CPose2D odo(odometry);
	if (!m_opts.enabled)
		return odometry;
	if (!m_lastOdometry)
		m_pose = odo;
	else
	{
		const CPose2D inc = odo - *m_lastOdometry;
		m_pose = m_pose + inc;
		m_variance += std::pow(
		    m_opts.odometry_rotation_noise * std::abs(inc.phi()) +
		        mrpt::DEG2RAD(m_opts.odometry_heading_noise_deg) * inc.norm(),
		    2);
	}
	m_lastOdometry = odo;
	if (m_lastCheck)
	{
		const CPose2D since = odo - *m_lastCheck;
		if (since.norm() < m_opts.check_distance &&
		    std::abs(since.phi()) < mrpt::DEG2RAD(m_opts.check_deg))
			return m_pose.asTPose();
	}
	m_lastCheck = odo;

	std::vector<TLineSegment> walls;
	const auto seg = segmentScan(filterScan(scan, m_filter), m_segmentation);
	for (const auto& s : seg.segments)
		if (s.length() >= m_opts.min_wall_length)
			walls.push_back(s);
	std::optional<double> d;
	double measured = 0;
	const auto pairs = pairWalls(m_map, walls, m_pose, m_opts, d, &measured);
	if (m_opts.manhattan_tolerance_deg > 0)
	{
		// Walls along the building's axes give the heading absolutely (no
		// error adds up): they win when there are enough of them.
		if (!m_axis)
		{
			m_axisVotes.add(walls, m_pose.phi());
			m_axis = m_axisVotes.axis(
			    m_opts.manhattan_axis_length, m_opts.manhattan_axis_share);
		}
		if (const auto a = m_axis ? axisHeading(walls, m_pose, *m_axis, m_opts)
		                          : std::nullopt)
		{
			d = a->first;
			measured = a->second;
		}
	}
	// A Kalman update of the heading: the walls' direction (the fits'
	// variance, plus a floor for what the fits do not see: ragged walls,
	// small pairing errors) against the odometry's drift since the last
	// check; a correction beyond 3 sigma is a false pairing.
	const double r =
	    measured + std::pow(mrpt::DEG2RAD(m_opts.wall_sigma_deg), 2);
	if (d && std::abs(*d) <= 3 * std::sqrt(m_variance + r))
	{
		const double k = m_variance / (m_variance + r);
		m_pose = CPose2D(m_pose.x(), m_pose.y(), m_pose.phi() + k * *d);
		m_variance *= 1 - k;
		m_accepted++;
	}
	else if (!m_map.empty())
		m_rejected++;
	// New walls join the map; those out of reach leave it.
	for (size_t i = 0; i < walls.size(); i++)
		if (pairs[i] < 0)
			m_map.push_back(transformed(walls[i], m_pose));
	const TPoint2D here(m_pose.x(), m_pose.y());
	m_map.erase(
	    std::remove_if(
	        m_map.begin(), m_map.end(),
	        [&](const TLineSegment& s)
	        {
		        const TPoint2D ab = s.p1 - s.p0, ap = here - s.p0;
		        const double t = std::clamp(
		            (ap.x * ab.x + ap.y * ab.y) / std::max(1e-9, ab.sqrNorm()),
		            0.0, 1.0);
		        return (here - (s.p0 + ab * t)).norm() > m_opts.map_radius;
	        }),
	    m_map.end());
	return m_pose.asTPose();
}

}  // namespace gvgmap::laser
