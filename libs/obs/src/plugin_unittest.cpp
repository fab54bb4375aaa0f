/* The library as an MRPT plugin: stock rawlog-edit loads it with -p and then
 * reads rawlogs holding our observation classes. */
#include <gtest/gtest.h>
#include <gvgmap/obs/CObservationGvgMeetPoint.h>
#include <gvgmap/obs/CObservationGvgScanFeatures.h>
#include <mrpt/core/Clock.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/serialization/CArchive.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "unittest_helpers.h"

namespace
{
const char* kRawlogEdit = "/usr/bin/rawlog-edit";

std::string pluginPath()
{
	return std::string(GVGMAP_BINARY_DIR) + "/lib/libgvgmap-plugin.so";
}

/** Runs a shell command, returns its stdout+stderr and exit status. */
std::string run(const std::string& cmd, int& status)
{
	std::string out;
	FILE* p = ::popen((cmd + " 2>&1 </dev/null").c_str(), "r");
	if (!p)
	{
		status = -1;
		return out;
	}
	char buf[4096];
	size_t n;
	while ((n = std::fread(buf, 1, sizeof(buf), p)) > 0)
		out.append(buf, n);
	status = ::pclose(p);
	return out;
}

void writeTinyRawlog(const std::string& file)
{
	mrpt::io::CFileGZOutputStream f(file);
	auto arch = mrpt::serialization::archiveFrom(f);

	auto scan = mrpt::obs::CObservation2DRangeScan::Create();
	scan->sensorLabel = "LASER";
	scan->timestamp = mrpt::Clock::fromDouble(1000.0);
	scan->aperture = static_cast<float>(M_PI);
	scan->resizeScan(3);
	for (size_t i = 0; i < 3; i++)
	{
		scan->setScanRange(i, 1.0f + i);
		scan->setScanRangeValidity(i, true);
	}
	arch << *scan;

	auto feat = gvgmap::obs::CObservationGvgScanFeatures::Create();
	feat->sensorLabel = "GVG_FEATURES";
	feat->timestamp = mrpt::Clock::fromDouble(1000.0);
	feat->sourceSensorLabel = "LASER";
	feat->features = gvgmap::obs::test::sampleFeatures();
	arch << *feat;

	auto mp = gvgmap::obs::CObservationGvgMeetPoint::Create();
	mp->sensorLabel = "GVG_NODE";
	mp->timestamp = mrpt::Clock::fromDouble(1001.0);
	mp->meetPoint = gvgmap::obs::test::sampleMeetPoint();
	arch << *mp;
}
}  // namespace

TEST(plugin, rawlogEditInfoLoadsOurClasses)
{
	if (!std::filesystem::exists(kRawlogEdit))
		GTEST_SKIP() << kRawlogEdit
		             << " not installed (Debian package mrpt-apps): plugin "
		                "test skipped";
	ASSERT_TRUE(std::filesystem::exists(pluginPath())) << pluginPath();

	gvgmap::obs::test::TempDir dir("plugin");
	const std::string file = dir.file("tiny.rawlog");
	writeTinyRawlog(file);

	int status = 0;
	const std::string out =
	    run(std::string(kRawlogEdit) + " -p '" + pluginPath() +
	            "' --info -i '" + file + "'",
	        status);
	EXPECT_EQ(status, 0) << out;

	std::smatch m;
	ASSERT_TRUE(std::regex_search(
	    out, m, std::regex(R"(Overall number of objects\s*:\s*(\d+))")))
	    << out;
	EXPECT_EQ(m[1].str(), "3") << out;
	EXPECT_NE(
	    out.find("Observations format               : Yes"), std::string::npos)
	    << out;
	EXPECT_NE(out.find("GVG_FEATURES"), std::string::npos) << out;
	EXPECT_NE(out.find("GVG_NODE"), std::string::npos) << out;
	EXPECT_NE(out.find("LASER"), std::string::npos) << out;
	EXPECT_EQ(out.find("not registered"), std::string::npos) << out;
}

TEST(plugin, rawlogEditWithoutPluginCannotReadThem)
{
	// The control experiment: the classes really come from the plugin.
	if (!std::filesystem::exists(kRawlogEdit))
		GTEST_SKIP() << kRawlogEdit
		             << " not installed (Debian package mrpt-apps): plugin "
		                "test skipped";
	gvgmap::obs::test::TempDir dir("noplugin");
	const std::string file = dir.file("tiny.rawlog");
	writeTinyRawlog(file);
	int status = 0;
	const std::string out =
	    run(std::string(kRawlogEdit) + " --info -i '" + file + "'", status);
	std::smatch m;
	ASSERT_TRUE(std::regex_search(
	    out, m, std::regex(R"(Overall number of objects\s*:\s*(\d+))")))
	    << out;
	EXPECT_NE(m[1].str(), "3") << out;
	EXPECT_NE(out.find("CObservationGvgScanFeatures"), std::string::npos)
	    << out;
}

TEST(plugin, rawlogEditExportTxtUsesOurRows)
{
	if (!std::filesystem::exists(kRawlogEdit))
		GTEST_SKIP() << kRawlogEdit
		             << " not installed (Debian package mrpt-apps): plugin "
		                "test skipped";
	gvgmap::obs::test::TempDir dir("exporttxt");
	const std::string file = dir.file("tiny.rawlog");
	writeTinyRawlog(file);
	int status = 0;
	// rawlog-edit 2.5.8 names the outputs "<dir><name>_<label>.txt" (no
	// separator after the directory): run it from the rawlog's directory.
	const std::string out =
	    run("cd '" + dir.path().string() + "' && " + kRawlogEdit + " -p '" +
	            pluginPath() + "' --export-txt -i tiny.rawlog",
	        status);
	EXPECT_EQ(status, 0) << out;

	const auto readLines = [](const std::string& f)
	{
		std::vector<std::string> lines;
		std::ifstream in(f);
		for (std::string l; std::getline(in, l);)
			if (!l.empty())
				lines.push_back(l);
		return lines;
	};
	// One file per sensor label, "<rawlog without extension>_<label>.txt":
	const auto feat = readLines(dir.file("tiny_GVG_FEATURES.txt"));
	ASSERT_EQ(feat.size(), 2u) << out;  // header + one row
	EXPECT_NE(feat[0].find("SEGMENTS"), std::string::npos) << feat[0];
	EXPECT_NE(feat[0].find("BEST_HYP_CONF"), std::string::npos) << feat[0];
	std::istringstream row(feat[1]);
	std::vector<std::string> v;
	for (std::string w; row >> w;)
		v.push_back(w);
	ASSERT_EQ(v.size(), 11u) << feat[1];  // timestamp + our 10 columns
	EXPECT_EQ(v[1], "2");                 // segments
	EXPECT_EQ(v[10], "0.75000");          // best hypothesis confidence

	const auto node = readLines(dir.file("tiny_GVG_NODE.txt"));
	ASSERT_EQ(node.size(), 2u) << out;
	EXPECT_NE(node[1].find(" 42 "), std::string::npos) << node[1];
}
