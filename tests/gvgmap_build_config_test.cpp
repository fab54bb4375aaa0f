/* gvgmap-build options: --write-config dumps every option, and config
 * files with the defaults change nothing. */
#include <gtest/gtest.h>
#include <gvgmap/mapping/CMapBuilderApp.h>
#include <mrpt/config/CConfigFile.h>

#include <regex>
#include <set>

#include "gvgmap_test_helpers.h"

using namespace gvgmap::test;

namespace
{
/** Library sources whose options are not gvgmap-build's (evaluation
 * baselines with their own options). */
const std::set<std::string> kNotAppOptions = {
    "gridVoronoi.cpp", "referenceGrid.cpp", "referenceEval.cpp",
    // gvgmap-explore's options (config-ini/gvgmap-explore.ini)
    "CGvgExplorer.cpp", "CWallHeading.cpp", "CScanMatcher.cpp",
    "frontiers.cpp"};

/** Every key name the loadFromConfigFile() of the library sources read
 * (MRPT_LOAD_CONFIG_VAR, ..._DEGREES, c.read_xxx(section, "key")). */
/** Option keys read by the sources of the given libraries (default: what
 * gvgmap-build uses; libs/sim holds gvgmap-sim's options). */
std::set<std::string> keysReadBySources(
    bool appOptionsOnly, const std::set<std::string>& libs = {
                             "laser", "gvg", "topo", "obs", "mapping"})
{
	const std::regex loadVar(R"(MRPT_LOAD_CONFIG_VAR\s*\(\s*(\w+))");
	const std::regex loadDeg(
	    R"(MRPT_LOAD_HERE_CONFIG_VAR_DEGREES\s*\(\s*(\w+))");
	const std::regex readFn(
	    R"(\.read_(?:double|int|bool|string|float|uint64_t)\s*\(\s*\w+\s*,\s*"(\w+)\")");
	std::set<std::string> keys;
	size_t files = 0;
	for (const auto& e :
	     fs::recursive_directory_iterator(fs::path(GVGMAP_SOURCE_DIR) / "libs"))
	{
		const std::string name = e.path().filename().string();
		if (e.path().extension() != ".cpp" ||
		    e.path().parent_path().filename() != "src" ||
		    !libs.count(
		        e.path().parent_path().parent_path().filename().string()) ||
		    contains(name, "_unittest") ||
		    (appOptionsOnly && kNotAppOptions.count(name)))
			continue;
		files++;
		const std::string text = readText(e.path().string());
		for (const auto* re : {&loadVar, &loadDeg, &readFn})
			for (std::sregex_iterator m(text.begin(), text.end(), *re), end;
			     m != end; ++m)
				keys.insert((*m)[1].str());
	}
	EXPECT_GT(files, 4u) << "library sources not found";
	return keys;
}

std::set<std::string> keysInIni(const std::string& file)
{
	mrpt::config::CConfigFile ini(file);
	std::vector<std::string> sections, sectionKeys;
	ini.getAllSections(sections);
	std::set<std::string> keys;
	for (const auto& s : sections)
	{
		ini.getAllKeys(s, sectionKeys);
		keys.insert(sectionKeys.begin(), sectionKeys.end());
	}
	return keys;
}
}  // namespace

TEST(GvgmapBuildConfig, writeConfigWritesEveryOption)
{
	const std::string dir = freshDir("config_write");
	const std::string ini = dir + "/out.ini";
	const auto run = runApp({"--write-config", ini}, dir);
	ASSERT_EQ(run.exitCode, 0) << run.err;
	EXPECT_EQ(run.err, "");
	ASSERT_TRUE(fs::exists(ini));

	mrpt::config::CConfigFile cfg(ini);
	std::vector<std::string> sections;
	cfg.getAllSections(sections);
	const std::set<std::string> got(sections.begin(), sections.end());
	for (const char* s :
	     {"scan_filter", "segmentation", "wall_tracker", "events", "hypotheses",
	      "local_gvg", "gvg_builder", "layout", "output"})
		EXPECT_TRUE(got.count(s)) << "no section [" << s << "]";

	// The values are the compiled-in defaults:
	const gvgmap::mapping::TMapBuildOptions def;
	EXPECT_EQ(
	    cfg.read_double("gvg_builder", "max_odometry_jump", -1),
	    def.builder.max_odometry_jump);
	EXPECT_EQ(
	    cfg.read_double("gvg_builder", "revisit_gate", -1),
	    def.builder.revisit_gate);
	EXPECT_EQ(
	    cfg.read_uint64_t("output", "render_every_n_scans", 0),
	    def.render_every_n_scans);
	EXPECT_EQ(
	    cfg.read_uint64_t("output", "render_every_n_points", 0),
	    def.render_every_n_points);
	EXPECT_EQ(
	    cfg.read_double("output", "png_resolution", -1), def.png_resolution);
	EXPECT_EQ(
	    cfg.read_bool("output", "write_annotated_rawlog", false),
	    def.write_annotated_rawlog);
	EXPECT_TRUE(cfg.keyExists("output", "laser_label"));

	const auto written = keysInIni(ini);
	const auto read = keysReadBySources(true);
	const auto readAnywhere = keysReadBySources(false);
	EXPECT_GT(read.size(), 50u) << "option sources not found?";
	for (const auto& k : read)
		EXPECT_TRUE(written.count(k))
		    << "option '" << k << "' is read but not written by --write-config";
	for (const auto& k : written)
		EXPECT_TRUE(readAnywhere.count(k))
		    << "option '" << k << "' is written but never read";
}

namespace
{
size_t nodesOf(const std::string& outDir)
{
	const auto n = jsonNumber(readText(outDir + "/report.json"), "nodes");
	EXPECT_TRUE(n) << outDir;
	return n ? size_t(*n) : 0;
}

/** The report without what legitimately varies between runs. */
std::string stableReport(const std::string& outDir)
{
	std::string r = readText(outDir + "/report.json");
	for (const char* key : {"laser_us_per_scan_median", "wall_time_s"})
		r = std::regex_replace(
		    r, std::regex(std::string("\"") + key + "\": [^,\n]+"),
		    std::string("\"") + key + "\": X");
	return r;
}

void expectSameSenaMap(const std::string& tag, const std::string& ini)
{
	const std::string dir = freshDir(tag);
	const auto plain = buildMap(senaRawlog(), dir + "/plain");
	ASSERT_EQ(plain.exitCode, 0) << plain.err;
	const auto withIni =
	    buildMap(senaRawlog(), dir + "/with-ini", {"--config", ini});
	ASSERT_EQ(withIni.exitCode, 0) << withIni.err;
	EXPECT_EQ(nodesOf(dir + "/with-ini"), nodesOf(dir + "/plain"));
	EXPECT_GT(nodesOf(dir + "/plain"), 0u);
	EXPECT_EQ(stableReport(dir + "/with-ini"), stableReport(dir + "/plain"));
	EXPECT_EQ(
	    readText(dir + "/with-ini/map.json"),
	    readText(dir + "/plain/map.json"));
}
}  // namespace

TEST(GvgmapBuildConfig, writtenDefaultsGiveTheSameMapAsNoConfig)
{
	if (!fs::exists(senaRawlog()))
		GTEST_SKIP() << senaRawlog() << " not found: test skipped";
	const std::string dir = freshDir("config_roundtrip_ini");
	const std::string ini = dir + "/defaults.ini";
	ASSERT_EQ(runApp({"--write-config", ini}, dir).exitCode, 0);
	expectSameSenaMap("config_roundtrip", ini);
}

TEST(GvgmapBuildConfig, shippedConfigGivesTheSameMapAsNoConfig)
{
	const std::string ini =
	    std::string(GVGMAP_SOURCE_DIR) + "/config-ini/gvgmap-build.ini";
	if (!fs::exists(ini))
		GTEST_SKIP() << ini << " does not exist yet: test skipped";
	if (!fs::exists(senaRawlog()))
		GTEST_SKIP() << senaRawlog() << " not found: test skipped";
	expectSameSenaMap("config_shipped", ini);
}

TEST(GvgmapBuildConfig, laserLabelMatchingNoScanIsReported)
{
	// A laser_label that no scan has maps nothing: that must not look like
	// a successful run with an empty map.
	if (!fs::exists(senaRawlog()))
		GTEST_SKIP() << senaRawlog() << " not found: test skipped";
	const std::string dir = freshDir("config_wrong_label");
	const std::string ini = dir + "/wrong-label.ini";
	writeText(ini, "[output]\nlaser_label = NO_SUCH_LASER\n");
	const auto run = buildMap(senaRawlog(), dir + "/out", {"--config", ini});
	const std::string report = readText(dir + "/out/report.json");
	EXPECT_EQ(jsonNumber(report, "scans"), 0.0) << report;
	bool named = contains(run.err, "NO_SUCH_LASER");
	if (const auto w = jsonStringArray(report, "warnings"))
		for (const auto& s : *w)
			named = named || contains(s, "NO_SUCH_LASER");
	EXPECT_TRUE(named) << "exit " << run.exitCode
	                   << ", 0 scans mapped and neither stderr "
	                   << "nor report.json names the unmatched laser label: "
	                   << run.err << report;
}

TEST(GvgmapSimConfig, writeConfigWritesEveryOption)
{
	const std::string dir = freshDir("sim_config_keys");
	const std::string ini = dir + "/all.ini";
	const auto r = runShell(
	    shellQuote(std::string(GVGMAP_BINARY_DIR) + "/bin/gvgmap-sim") +
	        " --write-config " + shellQuote(ini),
	    dir);
	ASSERT_EQ(r.exitCode, 0) << r.err;
	const auto written = keysInIni(ini);
	const auto read = keysReadBySources(false, {"sim"});
	EXPECT_GT(read.size(), 50u);
	for (const auto& k : read)
		EXPECT_TRUE(written.count(k))
		    << "option '" << k << "' is read but not written by --write-config";
	for (const auto& k : written)
		EXPECT_TRUE(read.count(k))
		    << "option '" << k << "' is written but never read";
}

TEST(ShippedConfigFiles, areWhatWriteConfigWritesEvenInPlace)
{
	// Each shipped ini is the app's --write-config output, and rewriting it
	// in place changes nothing (MRPT's CConfigFile used to keep the loaded
	// keys beside the new padded ones, doubling every key).
	for (const std::string app :
	     {"gvgmap-build", "gvgmap-sim", "gvgmap-explore"})
	{
		SCOPED_TRACE(app);
		const std::string shipped =
		    std::string(GVGMAP_SOURCE_DIR) + "/config-ini/" + app + ".ini";
		const std::string dir = freshDir("config_in_place_" + app);
		const std::string ini = dir + "/" + app + ".ini";
		fs::copy_file(shipped, ini);
		const std::string cmd =
		    shellQuote(std::string(GVGMAP_BINARY_DIR) + "/bin/" + app) +
		    " --write-config " + shellQuote(ini);
		ASSERT_EQ(runShell(cmd, dir).exitCode, 0);
		ASSERT_EQ(runShell(cmd, dir).exitCode, 0);
		EXPECT_EQ(readText(ini), readText(shipped))
		    << "regenerate " << shipped << " with: " << app
		    << " --write-config " << shipped;
		// No key twice in a section.
		std::string section;
		std::set<std::string> seen;
		std::istringstream lines(readText(shipped));
		size_t keys = 0;
		for (std::string l; std::getline(lines, l);)
		{
			std::smatch m;
			if (std::regex_match(l, m, std::regex(R"(\[(\w+)\].*)")))
				section = m[1];
			else if (std::regex_match(l, m, std::regex(R"(\s*(\w+)\s*=.*)")))
			{
				keys++;
				EXPECT_TRUE(seen.insert(section + "." + m[1].str()).second)
				    << section << "." << m[1] << " twice in " << shipped;
			}
		}
		EXPECT_GT(keys, 20u);
	}
}
