#include "internal.h"
#include <gvgmap/topo/textIo.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace gvgmap::topo::internal
{
void writePose(mrpt::serialization::CArchive& out, const mrpt::math::TPose2D& p)
{
	out << p.x << p.y << p.phi;
}

mrpt::math::TPose2D readPose(mrpt::serialization::CArchive& in)
{
	mrpt::math::TPose2D p;
	in >> p.x >> p.y >> p.phi;
	return p;
}

void writeAnnotations(
    mrpt::serialization::CArchive& out, const TAnnotations& list)
{
	uint32_t n = 0;
	for (const auto& a : list)
		if (a)
			n++;
	out << n;
	for (const auto& a : list)
		if (a)
			out << *a;
}

TAnnotations readAnnotations(mrpt::serialization::CArchive& in)
{
	const auto n = in.ReadAs<uint32_t>();
	TAnnotations list;
	// No reserve(n): a corrupted count must fail on reading, not allocating.
	for (uint32_t i = 0; i < n; i++)
	{
		auto a = in.ReadObject();
		if (!a)
			throw std::runtime_error("null annotation in archive");
		list.push_back(std::move(a));
	}
	return list;
}

}  // namespace gvgmap::topo::internal

namespace gvgmap::topo
{
void writeTextFileAtomically(
    const std::string& path, const std::function<void(std::ostream&)>& fill)
{
	const std::string tmp = path + ".tmp";
	try
	{
		{
			std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
			if (!f)
				throw std::runtime_error("cannot open " + tmp);
			fill(f);
			f.flush();
			if (!f)
				throw std::runtime_error("write error on " + tmp);
		}
		std::filesystem::rename(tmp, path);
	}
	catch (const std::exception& e)
	{
		std::error_code ec;
		std::filesystem::remove(tmp, ec);
		throw std::runtime_error(
		    "Cannot write '" + path + "': " + oneLine(e.what()));
	}
}

std::string oneLine(const std::string& what)
{
	// MRPT nests "==== MRPT exception ====", "Message: ...", "Location: ...",
	// "Call stack backtrace:" blocks, innermost last: keep the innermost
	// non-empty message, or else the first location (it may hold the
	// message of a wrapped std::exception).
	const auto trim = [](const std::string& l)
	{
		const auto b = l.find_first_not_of(" \t");
		const auto e = l.find_last_not_of(" \t\r");
		return b == std::string::npos ? std::string() : l.substr(b, e - b + 1);
	};
	const auto startsWith = [](const std::string& l, const char* p)
	{ return l.compare(0, std::char_traits<char>::length(p), p) == 0; };

	std::istringstream ss(what);
	std::string line, msg, current, location, plain;
	bool inMessage = false, mrptFormat = false;
	while (std::getline(ss, line))
	{
		const std::string t = trim(line);
		if (startsWith(t, "Message:"))
		{
			mrptFormat = true;
			inMessage = true;
			current = trim(t.substr(8));
			continue;
		}
		if (startsWith(t, "Location:") || startsWith(t, "====") ||
		    startsWith(t, "Original exception:") ||
		    startsWith(t, "Call stack backtrace:"))
		{
			if (inMessage && !current.empty())
				msg = current;
			inMessage = false;
			if (startsWith(t, "Location:") && location.empty())
				location = trim(t.substr(9));
			continue;
		}
		if (inMessage && !t.empty())
			current += (current.empty() ? "" : " ") + t;
		else if (!mrptFormat && !t.empty())
			plain += (plain.empty() ? "" : " ") + t;
	}
	if (inMessage && !current.empty())
		msg = current;
	if (!mrptFormat)
		return plain.empty() ? std::string("unknown error") : plain;
	if (!msg.empty())
		return msg;
	return location.empty() ? std::string("unknown error") : location;
}

}  // namespace gvgmap::topo
