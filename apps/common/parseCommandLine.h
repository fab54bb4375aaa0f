/* gvgmap apps: command-line parsing shared by every main(). */
#pragma once

#include <mrpt/3rdparty/tclap/CmdLine.h>

#include <iostream>
#include <optional>
#include <string>

namespace gvgmap::apps
{
/** Parses argv. Returns nullopt to go on, or the exit code to return:
 * 0 after --help / --version, 1 on a bad flag. MRPT's TCLAP returns false
 * (after printing the error or the help) instead of exiting, so an unknown
 * or malformed flag would otherwise be silently ignored. */
inline std::optional<int> parseCommandLine(
    TCLAP::CmdLine& cmd, int argc, char** argv, const std::string& app)
{
	try
	{
		if (cmd.parse(argc, argv))
			return std::nullopt;
	}
	catch (const TCLAP::ArgException& e)
	{
		std::cerr << app << ": " << e.error() << " (" << e.argId() << ")\n";
		return 1;
	}
	for (int i = 1; i < argc; i++)
	{
		const std::string a = argv[i];
		if (a == "--help" || a == "-h" || a == "--version")
			return 0;
	}
	return 1;
}

}  // namespace gvgmap::apps
