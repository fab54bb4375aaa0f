#include <gvgmap/obs/CCarmenLogReader.h>
#include <gvgmap/obs/CInputReader.h>
#include <gvgmap/obs/CRawlogReader.h>
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/system/string_utils.h>

#include <array>
#include <cctype>
#include <cmath>
#include <string>

#include "gz_streams.h"

namespace gvgmap::obs
{
CInputReader::CInputReader(std::string path) : m_path(std::move(path)) {}

CInputReader::~CInputReader() = default;

void CInputReader::setError(const std::string& oneLine)
{
	m_partial = true;
	m_error = firstLine(oneLine);
}

void CInputReader::addWarning(const std::string& oneLine)
{
	m_warningCount++;
	if (m_warnings.size() < kMaxWarnings)
		m_warnings.push_back(firstLine(oneLine));
}

std::string firstLine(const std::string& text)
{
	std::string s = text.substr(0, text.find('\n'));
	while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back())))
		s.pop_back();
	return s;
}

namespace
{
bool endsWith(const std::string& s, const std::string& suffix)
{
	return mrpt::system::strCmpI(
	    s.size() >= suffix.size() ? s.substr(s.size() - suffix.size())
	                              : std::string(),
	    suffix);
}

/** Looks at the first bytes of the (decompressed) file: MRPT archives start
 * with a class-name length byte with its high bit set, CARMEN logs are text
 * starting with a comment or a message name. */
bool looksLikeCarmen(const std::string& path)
{
	mrpt::io::CFileGZInputStream in;
	detail::openOrThrow(in, path);
	std::array<char, 64> buf{};
	const size_t n = in.Read(buf.data(), buf.size());
	if (n == 0 || n > buf.size())
		return false;
	const std::string head(buf.data(), n);
	const size_t b = head.find_first_not_of(" \t\r\n");
	if (b == std::string::npos)
		return false;
	if (head[b] == '#')
		return true;
	static const std::array<const char*, 8> kTypes = {
	    "PARAM",   "ODOM", "FLASER",      "RLASER",
	    "TRUEPOS", "SYNC", "ROBOTLASER1", "RAWLASER1"};
	for (const char* t : kTypes)
		if (head.compare(b, std::string(t).size(), t) == 0)
			return true;
	return false;
}
}  // namespace

CInputReader::Ptr openInput(const std::string& path)
{
	if (endsWith(path, ".log") || endsWith(path, ".log.gz"))
		return std::make_shared<CCarmenLogReader>(path);
	if (endsWith(path, ".rawlog") || endsWith(path, ".rawlog.gz"))
		return std::make_shared<CRawlogReader>(path);
	if (looksLikeCarmen(path))
		return std::make_shared<CCarmenLogReader>(path);
	return std::make_shared<CRawlogReader>(path);
}

bool isPossiblePose(const mrpt::math::TPose2D& p)
{
	return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.phi) &&
	       std::abs(p.x) <= kMaxOdometry_m && std::abs(p.y) <= kMaxOdometry_m;
}

bool accumulateOdometry(const TInputItem& it, mrpt::poses::CPose2D& odo)
{
	mrpt::poses::CPose2D next = odo;
	if (it.hasOdometryIncrement)
	{
		if (!isPossiblePose(it.odometryIncrement.asTPose()))
			return false;
		next = next + it.odometryIncrement;
	}
	if (auto o =
	        std::dynamic_pointer_cast<mrpt::obs::CObservationOdometry>(it.obs))
		next = o->odometry;
	if (it.hasOdometry)
		next = mrpt::poses::CPose2D(it.odometry);
	if (!isPossiblePose(next.asTPose()))
		return false;
	odo = next;
	return true;
}

}  // namespace gvgmap::obs
