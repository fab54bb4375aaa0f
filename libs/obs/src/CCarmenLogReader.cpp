#include <gvgmap/obs/CCarmenLogReader.h>
#include <mrpt/core/Clock.h>
#include <mrpt/core/format.h>
#include <mrpt/math/TTwist2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPose3D.h>

#include <charconv>
#include <cmath>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "gz_streams.h"

namespace gvgmap::obs
{
struct CCarmenLogReader::Impl
{
	explicit Impl(const std::string& path) : lines(path) {}
	detail::CGzLineReader lines;
	bool done = false;
	std::string line;
	std::vector<std::string_view> fields;
	//! Last timestamp of each stream (sensor label):
	std::map<std::string, double> lastTime;
};

namespace
{
void splitFields(const std::string& line, std::vector<std::string_view>& out)
{
	out.clear();
	const char* p = line.data();
	const char* end = p + line.size();
	while (p < end)
	{
		while (p < end && (*p == ' ' || *p == '\t'))
			++p;
		const char* b = p;
		while (p < end && *p != ' ' && *p != '\t')
			++p;
		if (p > b)
			out.emplace_back(b, static_cast<size_t>(p - b));
	}
}

/** Parses the fields of one message, reporting the first problem. */
class CFieldParser
{
public:
	CFieldParser(const std::vector<std::string_view>& f) : m_f(f) {}

	/** A finite number. */
	bool number(size_t i, double& v)
	{
		if (!any(i, v))
			return false;
		if (!std::isfinite(v))
			return fail(i, "is not a finite number");
		return true;
	}
	/** A number, possibly "nan"/"inf" (ranges). */
	bool any(size_t i, double& v)
	{
		if (i >= m_f.size())
			return fail(i, "is missing");
		const auto s = m_f[i];
		const char* b = s.data();
		if (!s.empty() && *b == '+')
			++b;
		const auto r = std::from_chars(b, s.data() + s.size(), v);
		if (r.ec != std::errc() || r.ptr != s.data() + s.size())
			return fail(i, "is not a number");
		return true;
	}
	/** A count in [0, maxCount]. */
	bool count(size_t i, size_t& n, size_t maxCount)
	{
		if (i >= m_f.size())
			return fail(i, "is missing");
		const auto s = m_f[i];
		unsigned long long v = 0;
		const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
		if (r.ec != std::errc() || r.ptr != s.data() + s.size())
			return fail(i, "is not a non-negative integer");
		if (v > maxCount)
			return fail(i, "is an implausible count");
		n = static_cast<size_t>(v);
		return true;
	}
	/** Total number of fields in [minN, maxN]. */
	bool size(size_t minN, size_t maxN)
	{
		if (m_f.size() >= minN && m_f.size() <= maxN)
			return true;
		const char* bound =
		    minN == maxN ? "" : (m_f.size() < minN ? "at least " : "at most ");
		m_why = mrpt::format(
		    "%.*s: expected %s%zu fields, got %zu",
		    static_cast<int>(m_f[0].size()), m_f[0].data(), bound,
		    m_f.size() < minN ? minN : maxN, m_f.size());
		return false;
	}
	const std::string& why() const { return m_why; }

private:
	bool fail(size_t i, const char* what)
	{
		const std::string tok =
		    i < m_f.size() ? std::string(m_f[i]) : std::string();
		m_why = mrpt::format(
		    "%.*s: field %zu%s%s%s %s", static_cast<int>(m_f[0].size()),
		    m_f[0].data(), i + 1, tok.empty() ? "" : " '", tok.c_str(),
		    tok.empty() ? "" : "'", what);
		return false;
	}

	const std::vector<std::string_view>& m_f;
	std::string m_why;
};

constexpr size_t kMaxBeams = 100000;

void setRanges(
    mrpt::obs::CObservation2DRangeScan& scan, const std::vector<double>& r,
    double maxRange)
{
	scan.resizeScan(r.size());
	for (size_t i = 0; i < r.size(); i++)
	{
		const bool valid = std::isfinite(r[i]) && r[i] > 0 && r[i] < maxRange;
		// Keep what the log says (0, max range...) unless it is no number:
		scan.setScanRange(
		    i, static_cast<float>(std::isfinite(r[i]) ? r[i] : maxRange));
		scan.setScanRangeValidity(i, valid);
	}
}

/** ODOM x y theta tv rv accel timestamp [host logger_timestamp] */
bool parseOdom(
    const std::vector<std::string_view>& f, TInputItem& item, double& t,
    std::string& why)
{
	CFieldParser p(f);
	double x, y, th, tv, rv, acc;
	if (!p.size(8, 10) || !p.number(1, x) || !p.number(2, y) ||
	    !p.number(3, th) || !p.number(4, tv) || !p.number(5, rv) ||
	    !p.number(6, acc) || !p.number(7, t))
	{
		why = p.why();
		return false;
	}
	auto o = mrpt::obs::CObservationOdometry::Create();
	o->sensorLabel = "ODOM";
	o->timestamp = mrpt::Clock::fromDouble(t);
	o->odometry = mrpt::poses::CPose2D(x, y, th);
	o->hasVelocities = true;
	o->velocityLocal = mrpt::math::TTwist2D(tv, 0, rv);
	item.obs = o;
	item.hasOdometry = true;
	item.odometry = mrpt::math::TPose2D(x, y, th);
	return true;
}

/** FLASER|RLASER n r1..rn x y theta odom_x odom_y odom_theta timestamp
 * [host logger_timestamp] */
bool parseFlaser(
    const std::vector<std::string_view>& f, double maxRange, TInputItem& item,
    double& t, std::string& why)
{
	CFieldParser p(f);
	size_t n = 0;
	if (!p.size(2, f.size()) || !p.count(1, n, kMaxBeams) ||
	    !p.size(n + 9, n + 11))
	{
		why = p.why();
		return false;
	}
	std::vector<double> r(n);
	for (size_t i = 0; i < n; i++)
		if (!p.any(2 + i, r[i]))
		{
			why = p.why();
			return false;
		}
	double v[7];
	for (size_t k = 0; k < 7; k++)
		if (!p.number(2 + n + k, v[k]))
		{
			why = p.why();
			return false;
		}
	t = v[6];

	auto scan = mrpt::obs::CObservation2DRangeScan::Create();
	scan->sensorLabel = std::string(f[0]);
	scan->timestamp = mrpt::Clock::fromDouble(t);
	scan->aperture = static_cast<float>(M_PI);
	scan->rightToLeft = true;
	scan->maxRange = static_cast<float>(maxRange);
	scan->sensorPose = mrpt::poses::CPose3D();
	setRanges(*scan, r, maxRange);

	item.obs = scan;
	item.hasTruth = true;
	item.truth = mrpt::math::TPose2D(v[0], v[1], v[2]);
	item.hasOdometry = true;
	item.odometry = mrpt::math::TPose2D(v[3], v[4], v[5]);
	return true;
}

/** ROBOTLASER1 type start fov res max_range accuracy remission_mode
 * n r1..rn m e1..em laser_x laser_y laser_theta robot_x robot_y robot_theta
 * tv rv forward_safety side_safety turn_axis timestamp [host logger_ts] */
bool parseRobotLaser(
    const std::vector<std::string_view>& f, double defaultMaxRange,
    TInputItem& item, double& t, std::string& why)
{
	CFieldParser p(f);
	double hdr[7];
	size_t n = 0, m = 0;
	if (!p.size(10, f.size()))
	{
		why = p.why();
		return false;
	}
	for (size_t k = 0; k < 7; k++)
		if (!p.number(1 + k, hdr[k]))
		{
			why = p.why();
			return false;
		}
	if (!p.count(8, n, kMaxBeams) || !p.count(9 + n, m, kMaxBeams) ||
	    !p.size(22 + n + m, 24 + n + m))
	{
		why = p.why();
		return false;
	}
	std::vector<double> r(n);
	for (size_t i = 0; i < n; i++)
		if (!p.any(9 + i, r[i]))
		{
			why = p.why();
			return false;
		}
	double v[12];
	const size_t first = 10 + n + m;
	for (size_t k = 0; k < 12; k++)
		if (!p.number(first + k, v[k]))
		{
			why = p.why();
			return false;
		}
	t = v[11];

	const double startAngle = hdr[1], fov = hdr[2], res = hdr[3];
	const double maxRange = hdr[4] > 0 ? hdr[4] : defaultMaxRange;
	// MRPT spreads the beams over [-aperture/2, aperture/2]; CARMEN puts
	// beam i at start + i * res: rotate the sensor by the centre offset.
	const double aperture = (n > 1 && res > 0) ? res * double(n - 1) : fov;
	const mrpt::poses::CPose2D laser(v[0], v[1], v[2]), robot(v[3], v[4], v[5]);
	const mrpt::poses::CPose2D onRobot =
	    (laser - robot) +
	    mrpt::poses::CPose2D(0, 0, startAngle + 0.5 * aperture);

	auto scan = mrpt::obs::CObservation2DRangeScan::Create();
	scan->sensorLabel = std::string(f[0]);
	scan->timestamp = mrpt::Clock::fromDouble(t);
	scan->aperture = static_cast<float>(aperture);
	scan->rightToLeft = true;
	scan->maxRange = static_cast<float>(maxRange);
	scan->sensorPose = mrpt::poses::CPose3D(onRobot);
	setRanges(*scan, r, maxRange);

	item.obs = scan;
	item.hasTruth = true;
	item.truth = robot.asTPose();
	return true;
}
}  // namespace

CCarmenLogReader::CCarmenLogReader(const std::string& path)
    : CCarmenLogReader(path, TOptions())
{
}

CCarmenLogReader::CCarmenLogReader(
    const std::string& path, const TOptions& options)
    : CInputReader(path),
      m_impl(std::make_unique<Impl>(path)),
      m_options(options)
{
}

CCarmenLogReader::~CCarmenLogReader() = default;

double CCarmenLogReader::progress() const
{
	return m_impl->lines.fraction();
}

size_t CCarmenLogReader::linesRead() const
{
	return m_impl->lines.lineNumber();
}

bool CCarmenLogReader::next(TInputItem& out)
{
	auto& m = *m_impl;
	if (m.done)
		return false;
	while (m.lines.getLine(m.line))
	{
		const size_t lineNo = m.lines.lineNumber();
		splitFields(m.line, m.fields);
		if (m.fields.empty() || m.fields[0][0] == '#')
			continue;

		const auto type = m.fields[0];
		const bool isOdom = type == "ODOM";
		const bool isFlaser = type == "FLASER" || type == "RLASER";
		const bool isRobotLaser = type == "ROBOTLASER1";
		if ((isOdom && !m_options.readOdometry) ||
		    ((isFlaser || isRobotLaser) && !m_options.readScans) ||
		    (!isOdom && !isFlaser && !isRobotLaser))
		{
			m_skipped++;
			continue;
		}

		TInputItem item;
		double t = 0;
		std::string why;
		const bool ok =
		    isOdom ? parseOdom(m.fields, item, t, why)
		    : isFlaser
		        ? parseFlaser(m.fields, m_options.maxRange, item, t, why)
		        : parseRobotLaser(m.fields, m_options.maxRange, item, t, why);
		if (!ok)
		{
			addWarning(path() + ":" + std::to_string(lineNo) + ": " + why);
			continue;
		}
		const auto [last, isNew] =
		    m.lastTime.try_emplace(item.obs->sensorLabel, t);
		if (!isNew && t < last->second)
			addWarning(mrpt::format(
			    "%s:%zu: %s timestamp %.6f goes backwards (previous %.6f)",
			    path().c_str(), lineNo, item.obs->sensorLabel.c_str(), t,
			    last->second));
		last->second = t;

		item.lineNumber = lineNo;
		if (isOdom)
			m_odometry++;
		else
			m_scans++;
		out = std::move(item);
		countItem();
		return true;
	}
	m.done = true;
	if (m.lines.failed())
		setError(
		    path() + ":" + std::to_string(m.lines.lineNumber() + 1) + ": " +
		    m.lines.failure());
	return false;
}

}  // namespace gvgmap::obs
