/* gvgmap apps: --write-config, shared by every main(). */
#pragma once

#include <mrpt/config/CConfigFile.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>

namespace gvgmap::apps
{
/** Writes `header` (comment lines) and the options that `save` puts into
 * a fresh config file, replacing `path` atomically (temp + rename).
 * Fresh: MRPT's CConfigFile loads an existing file and writes its padded
 * keys beside the loaded ones, so regenerating in place doubled every key. */
inline void writeConfigFile(
    const std::string& path, const std::string& header,
    const std::function<void(mrpt::config::CConfigFileBase&)>& save)
{
	const std::string body = path + ".body.tmp", tmp = path + ".tmp";
	std::filesystem::remove(body);
	{
		mrpt::config::CConfigFile out(body);
		save(out);
		out.writeNow();
	}
	std::ifstream in(body);
	if (!in)
		throw std::runtime_error(path + ": cannot write config file");
	std::stringstream ss;
	ss << in.rdbuf();
	in.close();
	std::filesystem::remove(body);
	{
		std::ofstream f(tmp);
		f << header << "\n" << ss.str();
		if (!f)
			throw std::runtime_error(path + ": cannot write config file");
	}
	std::filesystem::rename(tmp, path);
}

}  // namespace gvgmap::apps
