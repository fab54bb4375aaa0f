/* gvgmap-eval --gt end to end: a simulated drive through the T junction
 * world, mapped by gvgmap-build, scored against its ground_truth.json. */
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>

#include "gvgmap_test_helpers.h"

using namespace gvgmap::test;

namespace
{
std::string binary(const std::string& name)
{
	return std::string(GVGMAP_BINARY_DIR) + "/bin/" + name;
}
TRun run(
    const std::string& app, const std::vector<std::string>& args,
    const std::string& dir)
{
	std::string cmd = shellQuote(binary(app));
	for (const auto& a : args)
		cmd += " " + shellQuote(a);
	return runShell(cmd, dir);
}
}  // namespace

TEST(gvgmap_eval_gt, scoresASimulatedRun)
{
	const std::string dir = freshDir("eval_gt");
	const std::string world =
	    std::string(GVGMAP_SOURCE_DIR) + "/share/gvgmap/worlds/t_junction.yaml";
	const auto sim =
	    run("gvgmap-sim",
	        {"--world", world, "--waypoints", "-8,0;0,0;0,5", "--out",
	         dir + "/sim", "--no-camera", "--seed", "1", "--quiet"},
	        dir);
	ASSERT_EQ(sim.exitCode, 0) << sim.err;
	const auto b = buildMap(dir + "/sim/sim.rawlog", dir + "/map");
	ASSERT_EQ(b.exitCode, 0) << b.err;
	const std::string map = dir + "/map/map.gvgmap",
	                  gt = dir + "/sim/ground_truth.json";

	const auto e =
	    run("gvgmap-eval",
	        {"--map", map, "--gt", gt, "--json", dir + "/eval.json", "--png",
	         dir + "/eval.png"},
	        dir);
	ASSERT_EQ(e.exitCode, 0) << e.err;
	const auto j = nlohmann::json::parse(e.out);
	EXPECT_EQ(j, nlohmann::json::parse(readText(dir + "/eval.json")));
	EXPECT_TRUE(fs::exists(dir + "/eval.png"));
	EXPECT_TRUE(tmpFilesIn(dir).empty());
	EXPECT_DOUBLE_EQ(j["radius_m"].get<double>(), 0.5);  // --gt default
	// The world's truth: one T junction, three dead ends, three edges.
	EXPECT_EQ(j["meet_points"]["truth"].get<int>(), 4);
	EXPECT_EQ(j["junctions"]["truth"].get<int>(), 1);
	EXPECT_EQ(j["edges"]["truth"].get<int>(), 3);
	// The builder's quality is measured here, not asserted; the matches
	// are consistent with the counts.
	EXPECT_EQ(
	    j["junctions"]["matches"].size(),
	    j["junctions"]["matched"].get<size_t>());
	EXPECT_LE(j["junctions"]["matched"].get<int>(), 1);
	for (const char* k : {"precision", "recall", "f1", "median_error_m"})
		EXPECT_TRUE(j["junctions"][k].is_number()) << k;
	EXPECT_TRUE(j["topology_equal"].is_boolean());
	EXPECT_TRUE(j["edges"]["unmatched_truth"].is_array());

	// --details-png: one 300 px tile per junction no match holds, 4 a row;
	// with a radius of 1 cm none matches.
	const auto tight =
	    run("gvgmap-eval",
	        {"--map", map, "--gt", gt, "--radius", "0.01", "--details-png",
	         dir + "/details.png"},
	        dir);
	ASSERT_EQ(tight.exitCode, 0) << tight.err;
	const auto t = nlohmann::json::parse(tight.out)["junctions"];
	const int tiles = t["map"].get<int>() + t["truth"].get<int>();
	ASSERT_EQ(t["matched"].get<int>(), 0);
	const cv::Mat details = cv::imread(dir + "/details.png");
	ASSERT_FALSE(details.empty());
	EXPECT_EQ(details.cols, 300 * std::min(tiles, 4));
	EXPECT_EQ(details.rows, 300 * ((tiles + 3) / 4));

	const auto wide =
	    run("gvgmap-eval", {"--map", map, "--gt", gt, "--radius", "2"}, dir);
	ASSERT_EQ(wide.exitCode, 0) << wide.err;
	EXPECT_DOUBLE_EQ(
	    nlohmann::json::parse(wide.out)["radius_m"].get<double>(), 2.0);

	// Exactly one reference; --path-distance is for logs only; a bad file.
	const auto none = run("gvgmap-eval", {"--map", map}, dir);
	EXPECT_EQ(none.exitCode, 1);
	EXPECT_TRUE(contains(none.err, "exactly one of --reference-log"))
	    << none.err;
	const auto both = run(
	    "gvgmap-eval", {"--map", map, "--gt", gt, "--reference-log", gt}, dir);
	EXPECT_EQ(both.exitCode, 1);
	EXPECT_TRUE(contains(both.err, "exactly one of")) << both.err;
	const auto pd = run(
	    "gvgmap-eval", {"--map", map, "--gt", gt, "--path-distance", "2"}, dir);
	EXPECT_EQ(pd.exitCode, 1);
	writeText(dir + "/bad.json", "{\"world\": {}}");
	const auto bad =
	    run("gvgmap-eval", {"--map", map, "--gt", dir + "/bad.json"}, dir);
	EXPECT_EQ(bad.exitCode, 1);
	EXPECT_TRUE(contains(bad.err, "bad.json: gvg: missing")) << bad.err;
}

// Hokuyo-like lasers (240 deg x 683 beams, 270 deg x 1081 in the other
// beam order) on the same drives as a SICK: gvgmap-build finds the T
// junction and the crossing where they are (measured 2026-12-24: median
// errors 0.002-0.010 m, the SICK's 0.015 m).
TEST(gvgmap_eval_gt, wideLasersMapJunctionsWhereTheyAre)
{
	struct TLaser
	{
		const char* aperture;
		const char* beams;
		const char* rightToLeft;
	};
	for (const TLaser l :
	     {TLaser{"240", "683", "true"}, TLaser{"270", "1081", "false"}})
		for (const char* world : {"t_junction", "crossing"})
		{
			SCOPED_TRACE(std::string(world) + " " + l.aperture + " deg");
			const std::string dir =
			    freshDir(std::string("wide_laser_") + world + "_" + l.aperture);
			writeText(
			    dir + "/laser.ini", std::string("[laser]\naperture_deg = ") +
			                            l.aperture + "\nbeams = " + l.beams +
			                            "\nright_to_left = " + l.rightToLeft +
			                            "\n");
			const auto sim =
			    run("gvgmap-sim",
			        {"--world",
			         std::string(GVGMAP_SOURCE_DIR) + "/share/gvgmap/worlds/" +
			             world + ".yaml",
			         "--waypoints", "-8,0;0,0;0,8", "--config",
			         dir + "/laser.ini", "--out", dir + "/sim", "--no-camera",
			         "--seed", "1", "--quiet"},
			        dir);
			ASSERT_EQ(sim.exitCode, 0) << sim.err;
			const auto b = buildMap(dir + "/sim/sim.rawlog", dir + "/map");
			ASSERT_EQ(b.exitCode, 0) << b.err;
			const auto e =
			    run("gvgmap-eval",
			        {"--map", dir + "/map/map.gvgmap", "--gt",
			         dir + "/sim/ground_truth.json"},
			        dir);
			ASSERT_EQ(e.exitCode, 0) << e.err;
			const auto j = nlohmann::json::parse(e.out)["junctions"];
			EXPECT_EQ(j["map"].get<int>(), 1);
			EXPECT_EQ(j["matched"].get<int>(), 1);
			EXPECT_LT(j["median_error_m"].get<double>(), 0.05);
		}
}
