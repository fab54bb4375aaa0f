#include <gvgmap/sim/CLaserSimulator.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/exceptions.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace gvgmap::sim
{
mrpt::poses::CPose3D TLaserSimOptions::sensorPose() const
{
	return mrpt::poses::CPose3D(
	    pose_x, pose_y, pose_z, mrpt::DEG2RAD(pose_yaw_deg), 0, 0);
}

void TLaserSimOptions::loadFromConfigFile(
    const mrpt::config::CConfigFileBase& c, const std::string& s)
{
	sensor_label = c.read_string(s, "sensor_label", sensor_label);
	MRPT_LOAD_CONFIG_VAR(aperture_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(beams, int, c, s);
	MRPT_LOAD_CONFIG_VAR(max_range, double, c, s);
	MRPT_LOAD_CONFIG_VAR(range_std, double, c, s);
	MRPT_LOAD_CONFIG_VAR(right_to_left, bool, c, s);
	MRPT_LOAD_CONFIG_VAR(pose_x, double, c, s);
	MRPT_LOAD_CONFIG_VAR(pose_y, double, c, s);
	MRPT_LOAD_CONFIG_VAR(pose_z, double, c, s);
	MRPT_LOAD_CONFIG_VAR(pose_yaw_deg, double, c, s);
	MRPT_LOAD_CONFIG_VAR(rate_hz, double, c, s);
	MRPT_LOAD_CONFIG_VAR(dropout_prob, double, c, s);
	MRPT_LOAD_CONFIG_VAR(mixed_pixel_prob, double, c, s);
	ASSERT_GT_(aperture_deg, 0.0);
	ASSERT_LE_(aperture_deg, 360.0);
	ASSERT_GE_(beams, 2);
	ASSERT_GT_(max_range, 0.0);
	ASSERT_GE_(range_std, 0.0);
	ASSERT_GT_(rate_hz, 0.0);
}

void TLaserSimOptions::saveToConfigFile(
    mrpt::config::CConfigFileBase& c, const std::string& s) const
{
	c.write(s, "sensor_label", sensor_label, 30, 50, "label of the scans");
	MRPT_SAVE_CONFIG_VAR_COMMENT(aperture_deg, "[deg] field of view");
	MRPT_SAVE_CONFIG_VAR_COMMENT(beams, "beams per scan");
	MRPT_SAVE_CONFIG_VAR_COMMENT(max_range, "[m] no return beyond");
	MRPT_SAVE_CONFIG_VAR_COMMENT(range_std, "[m] Gaussian range noise");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    right_to_left, "true: beam 0 is the rightmost (MRPT's default)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(pose_x, "[m] laser on the robot");
	MRPT_SAVE_CONFIG_VAR_COMMENT(pose_y, "[m]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(pose_z, "[m] height of the scan plane");
	MRPT_SAVE_CONFIG_VAR_COMMENT(pose_yaw_deg, "[deg]");
	MRPT_SAVE_CONFIG_VAR_COMMENT(rate_hz, "[Hz] scans per second");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    dropout_prob, "probability that a beam returns nothing");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
	    mixed_pixel_prob,
	    "probability of a mixed-pixel range on a depth discontinuity");
}

CLaserSimulator::CLaserSimulator(const TWorld& world, const TLaserSimOptions& o)
    : m_opts(o)
{
	ASSERT_GE_(o.beams, 2);
	for (const auto& w : world.walls)
		m_segs.push_back({w.a.x, w.a.y, w.b.x, w.b.y});
	const double ap = mrpt::DEG2RAD(o.aperture_deg);
	m_step = ap / (o.beams - 1);
	m_firstAngle = -ap / 2;
	m_cos.resize(o.beams);
	m_sin.resize(o.beams);
	for (int i = 0; i < o.beams; i++)
	{
		const double a = m_firstAngle + i * m_step;
		m_cos[i] = std::cos(a);
		m_sin[i] = std::sin(a);
	}
}

void CLaserSimulator::castRanges(
    const mrpt::math::TPose2D& sp, std::vector<double>& ranges) const
{
	const int N = m_opts.beams;
	const double inf = std::numeric_limits<double>::infinity();
	ranges.assign(N, inf);
	const double c = std::cos(sp.phi), s = std::sin(sp.phi);
	const double R = m_opts.max_range;
	const double twoPi = 2 * M_PI;
	for (const TSeg& g : m_segs)
	{
		// End points in the sensor frame.
		const double dax = g.ax - sp.x, day = g.ay - sp.y;
		const double dbx = g.bx - sp.x, dby = g.by - sp.y;
		const double ax = c * dax + s * day, ay = -s * dax + c * day;
		const double bx = c * dbx + s * dby, by = -s * dbx + c * dby;
		const double ex = bx - ax, ey = by - ay;
		const double cross = ax * ey - ay * ex;  // 2x signed area (s, a, b)
		const double len2 = ex * ex + ey * ey;
		if (len2 <= 0 || std::abs(cross) < 1e-12)
			continue;  // seen edge-on
		// Distance from the sensor to the segment: skip what is out of range.
		const double t = std::clamp(-(ax * ex + ay * ey) / len2, 0.0, 1.0);
		const double px = ax + t * ex, py = ay + t * ey;
		if (px * px + py * py > R * R)
			continue;
		// Angular interval covered, counter-clockwise from its first end.
		double a0 = std::atan2(ay, ax), a1 = std::atan2(by, bx);
		if (cross < 0)
			std::swap(a0, a1);
		double span = a1 - a0;
		if (span < 0)
			span += twoPi;
		// Beam k sees angle m_firstAngle + k*step; try both 2pi aliases.
		double lo = a0 - m_firstAngle;
		lo = std::fmod(lo, twoPi);
		if (lo < 0)
			lo += twoPi;
		for (const double off : {0.0, -twoPi})
		{
			const double l = lo + off, h = l + span;
			int k0 = static_cast<int>(std::ceil(l / m_step - 1e-9));
			int k1 = static_cast<int>(std::floor(h / m_step + 1e-9));
			k0 = std::max(k0, 0);
			k1 = std::min(k1, N - 1);
			for (int k = k0; k <= k1; k++)
			{
				const double den = m_cos[k] * ey - m_sin[k] * ex;
				if (std::abs(den) < 1e-15)
					continue;
				const double r = cross / den;
				if (r > 0 && r < ranges[k])
					ranges[k] = r;
			}
		}
	}
	for (auto& r : ranges)
		if (r > R)
			r = inf;
}

void CLaserSimulator::simulate(
    const mrpt::math::TPose2D& robotPose,
    mrpt::obs::CObservation2DRangeScan& out, std::mt19937& rng) const
{
	const auto sensor = m_opts.sensorPose();
	const mrpt::math::TPose2D sp =
	    robotPose + mrpt::math::TPose2D(sensor.x(), sensor.y(), sensor.yaw());
	std::vector<double> r;
	castRanges(sp, r);
	const int N = m_opts.beams;
	std::normal_distribution<double> noise(0, m_opts.range_std);
	std::uniform_real_distribution<double> uni(0, 1);
	out.aperture = static_cast<float>(mrpt::DEG2RAD(m_opts.aperture_deg));
	out.rightToLeft = m_opts.right_to_left;
	out.maxRange = static_cast<float>(m_opts.max_range);
	out.stdError = static_cast<float>(m_opts.range_std);
	out.sensorPose = sensor;
	out.sensorLabel = m_opts.sensor_label;
	out.resizeScan(N);
	for (int i = 0; i < N; i++)
	{
		// castRanges works counter-clockwise (right to left).
		const int k = m_opts.right_to_left ? i : N - 1 - i;
		double range = r[k];
		bool valid = std::isfinite(range);
		if (valid && m_opts.mixed_pixel_prob > 0 && k + 1 < N &&
		    std::isfinite(r[k + 1]) && std::abs(r[k + 1] - range) > 0.3 &&
		    uni(rng) < m_opts.mixed_pixel_prob)
			range += uni(rng) * (r[k + 1] - range);
		if (valid && m_opts.dropout_prob > 0 && uni(rng) < m_opts.dropout_prob)
			valid = false;
		if (valid && m_opts.range_std > 0)
			range += noise(rng);
		if (valid && (range <= 0 || range >= m_opts.max_range))
			valid = false;
		out.setScanRange(i, valid ? static_cast<float>(range) : out.maxRange);
		out.setScanRangeValidity(i, valid);
	}
}

}  // namespace gvgmap::sim
