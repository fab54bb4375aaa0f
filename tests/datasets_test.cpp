/* datasets/make-sim-datasets.sh: the simulated datasets it generates from
 * the shipped worlds, with their exact ground truth, and gvgmap-build's
 * maps of them scored against it (--build): the batch pipeline a user runs
 * on a recorded rawlog, on logs whose true GVG is known. */
#include <filesystem>
#include <nlohmann/json.hpp>

#include "gvgmap_test_helpers.h"

using namespace gvgmap::test;
namespace fs = std::filesystem;

namespace
{
nlohmann::json readJson(const std::string& path)
{
	return nlohmann::json::parse(readText(path));
}
size_t trueJunctions(const nlohmann::json& gt)
{
	size_t n = 0;
	for (const auto& m : gt["gvg"]["meet_points"])
		n += m["degree"].get<int>() >= 3 ? 1 : 0;
	return n;
}
}  // namespace

TEST(datasets, makeSimDatasets)
{
	const std::string dir = freshDir("datasets");
	const std::string out = dir + "/sim";
	const auto r = runShell(
	    "env BIN=" + shellQuote(std::string(GVGMAP_BINARY_DIR) + "/bin") +
	        " bash " +
	        shellQuote(
	            std::string(GVGMAP_SOURCE_DIR) +
	            "/datasets/make-sim-datasets.sh") +
	        " --build " + shellQuote(out),
	    dir);
	ASSERT_EQ(r.exitCode, 0) << r.err;

	// t_junction: laser, odometry and camera images along the fixed path.
	ASSERT_TRUE(fs::exists(out + "/t_junction/sim.rawlog"));
	size_t images = 0;
	for (const auto& e : fs::directory_iterator(out + "/t_junction/sim_Images"))
		images += e.path().extension() == ".png" ? 1 : 0;
	EXPECT_GT(images, 50u);
	const auto tj = readJson(out + "/t_junction/ground_truth.json");
	EXPECT_EQ(tj["gvg"]["meet_points"].size(), 4u);  // one T, three ends
	ASSERT_EQ(trueJunctions(tj), 1u);
	for (const auto& m : tj["gvg"]["meet_points"])
		if (m["degree"].get<int>() == 3)
		{
			EXPECT_NEAR(m["x"].get<double>(), 0.0, 0.05);
			EXPECT_NEAR(m["y"].get<double>(), 0.25, 0.05);
		}

	// loop, office, grid3x3: recorded while exploring, until no path was
	// left.
	for (const auto& [world, junctions] :
	     {std::pair<std::string, size_t>{"loop", 2},
	      {"office", 5},
	      {"grid3x3", 9}})
	{
		ASSERT_TRUE(fs::exists(out + "/" + world + "/explore.rawlog")) << world;
		const auto rep = readJson(out + "/" + world + "/report.json");
		EXPECT_TRUE(rep["complete"].get<bool>()) << world;
		EXPECT_EQ(rep["collisions"].get<int>(), 0) << world;
		const auto gt = readJson(out + "/" + world + "/ground_truth.json");
		EXPECT_EQ(trueJunctions(gt), junctions) << world;
		EXPECT_GT(gt["poses"].size(), 100u) << world;
	}

	// gvgmap-build on them: the odometry is the simulator's noisy one; its
	// heading is corrected by scan matching against a reference scan 0.3 m
	// back (and not at every scan: the explorer turns in place at 10 Hz)
	// and by the walls. Before, ICP scan to scan put the crossings of
	// grid3x3 0.3 m off and left the loop's two junctions unmatched.
	auto junctions = [&](const std::string& w)
	{ return readJson(out + "/" + w + "/eval.json")["junctions"]; };
	for (const std::string w : {"t_junction", "loop", "grid3x3"})
	{
		const auto j = junctions(w);
		EXPECT_DOUBLE_EQ(j["precision"].get<double>(), 1.0) << w;
		EXPECT_DOUBLE_EQ(j["recall"].get<double>(), 1.0) << w;
		// measured: 0.015, 0.024, 0.013 m
		EXPECT_LT(j["median_error_m"].get<double>(), 0.1) << w;
	}
	// grid3x3's nine look-alike crossings: each one node, re-visited; and
	// its 12 dead ends.
	const auto grid = readJson(out + "/grid3x3/map/report.json");
	EXPECT_EQ(grid["nodes"].get<int>(), 21);
	EXPECT_EQ(grid["dead_ends"].get<int>(), 12);
	EXPECT_GE(grid["revisits"].get<int>(), 9);  // measured: 12
	// Every meet-point, dead ends included: loop and grid3x3 exactly; the
	// office's (measured 0.94 / 1.00: one door niche taken for a dead end;
	// 0.93 / 0.93 before junctions needed three exits the seen walls do
	// not close).
	auto meetPoints = [&](const std::string& w)
	{ return readJson(out + "/" + w + "/eval.json")["meet_points"]; };
	for (const std::string w : {"loop", "grid3x3"})
	{
		EXPECT_DOUBLE_EQ(meetPoints(w)["precision"].get<double>(), 1.0) << w;
		EXPECT_DOUBLE_EQ(meetPoints(w)["recall"].get<double>(), 1.0) << w;
	}
	EXPECT_GE(meetPoints("office")["precision"].get<double>(), 0.9);
	EXPECT_GE(meetPoints("office")["recall"].get<double>(), 0.9);
	// office: every door junction found, and none inside the rooms: their
	// walls close the ways the far views saw open (precision 0.42 before
	// [gvg_builder] closed_exit_reach).
	EXPECT_DOUBLE_EQ(junctions("office")["recall"].get<double>(), 1.0);
	EXPECT_DOUBLE_EQ(junctions("office")["precision"].get<double>(), 1.0);
	// measured: 0.02 m (0.27 m while re-visits rotated the heading by the
	// alignment of the exits, which bent the layout)
	EXPECT_LT(junctions("office")["median_error_m"].get<double>(), 0.1);

	// Without dead ends as nodes ([gvg_builder] dead_end_distance = 0):
	// 9 of grid3x3's 21 meet-points, its junctions only.
	const std::string ini = dir + "/no_dead_ends.ini";
	writeText(ini, "[gvg_builder]\ndead_end_distance = 0\n");
	const std::string bin = std::string(GVGMAP_BINARY_DIR) + "/bin/";
	const auto b = runShell(
	    shellQuote(bin + "gvgmap-build") + " --quiet --input " +
	        shellQuote(out + "/grid3x3/explore.rawlog") + " --out " +
	        shellQuote(dir + "/nde") + " --config " + shellQuote(ini) + " && " +
	        shellQuote(bin + "gvgmap-eval") + " --map " +
	        shellQuote(dir + "/nde/map.gvgmap") + " --gt " +
	        shellQuote(out + "/grid3x3/ground_truth.json") + " --json " +
	        shellQuote(dir + "/nde/eval.json"),
	    dir);
	ASSERT_EQ(b.exitCode, 0) << b.err;
	const auto all = readJson(dir + "/nde/eval.json")["meet_points"];
	EXPECT_EQ(all["truth"].get<int>(), 21);
	EXPECT_EQ(all["map"].get<int>(), 9);
	EXPECT_DOUBLE_EQ(all["precision"].get<double>(), 1.0);
}
