/* gvgmap-explore end to end, laser only, with the default sensor and
 * odometry noise: every shipped world complete, with no collision, the true
 * GVG topology and every meet-point within 0.5 m; the real building maps of
 * ../shared (complete, no collision, coverage, junction precision/recall
 * floors below the measured values; README, Results). */
#include <mrpt/core/bits_math.h>
#include <mrpt/math/wrap2pi.h>
#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <tuple>

#include "gvgmap_test_helpers.h"

using namespace gvgmap::test;

namespace
{
std::string exploreApp()
{
	return std::string(GVGMAP_BINARY_DIR) + "/bin/gvgmap-explore";
}
std::string world(const std::string& name)
{
	if (name.find('/') != std::string::npos)
		return name;  // a path (the real maps in ../shared)
	return std::string(GVGMAP_SOURCE_DIR) + "/share/gvgmap/worlds/" + name +
	       ".yaml";
}
/** The real building maps of ../shared (with a trailing '/'), or "" when
 * they are absent: the test is then skipped with kNoBuildingMaps. */
std::string buildingMaps()
{
	const std::string maps = std::string(GVGMAP_SHARED_DIR) + "/datasets/maps/";
	for (const char* f :
	     {"Freiburg79_scan.png", "lab_intel.png", "lab_intel_furnitures.png"})
		if (!fs::exists(maps + f))
			return "";
	return maps;
}
const char* const kNoBuildingMaps = GVGMAP_SHARED_DIR
    "/datasets/maps/ absent (../shared/datasets not beside "
    "the repository)";

// gvgmap-build on the recording of the exploration in `out`, scored by
// gvgmap-eval --gt; null (and a test failure) if either fails.
nlohmann::json buildAndScore(const std::string& out)
{
	const auto b = buildMap(out + "/explore.rawlog", out + "/built");
	EXPECT_EQ(b.exitCode, 0) << out << ": " << b.err;
	const auto e = runShell(
	    shellQuote(std::string(GVGMAP_BINARY_DIR) + "/bin/gvgmap-eval") +
	        " --map " + shellQuote(out + "/built/map.gvgmap") + " --gt " +
	        shellQuote(out + "/ground_truth.json"),
	    out);
	EXPECT_EQ(e.exitCode, 0) << e.err;
	if (b.exitCode != 0 || e.exitCode != 0)
		return nullptr;
	return nlohmann::json::parse(e.out);
}

// [m] from (x, y) to the nearest node of degree >= 3 of a map.json
double nearestJunction(const nlohmann::json& map, double x, double y)
{
	double nearest = 1e9;
	for (const auto& node : map["nodes"])
		if (node["degree"].get<int>() >= 3)
			nearest = std::min(
			    nearest, std::hypot(
			                 node["pose"]["x"].get<double>() - x,
			                 node["pose"]["y"].get<double>() - y));
	return nearest;
}
// [deg] the smallest angle between two exits of the junction node within
// 0.5 m of (x, y); 360 when there is none.
double minExitSeparation(const nlohmann::json& map, double x, double y)
{
	double least = 360;
	for (const auto& node : map["nodes"])
		if (node["degree"].get<int>() >= 3 &&
		    std::hypot(
		        node["pose"]["x"].get<double>() - x,
		        node["pose"]["y"].get<double>() - y) < 0.5)
			for (const auto& a : node["exits"])
				for (const auto& b : node["exits"])
					if (&a != &b)
						least = std::min(
						    least, mrpt::RAD2DEG(std::abs(mrpt::math::wrapToPi(
						               a["bearing"].get<double>() -
						               b["bearing"].get<double>()))));
	return least;
}
nlohmann::json explore(
    const std::string& name, const std::vector<std::string>& extra,
    int expectCode = 0, std::string* outDir = nullptr)
{
	// One folder per run and test: ctest -j runs these tests in parallel,
	// and two of them may explore the same world with the same flags.
	std::string tag =
	    std::string(
	        ::testing::UnitTest::GetInstance()->current_test_info()->name()) +
	    "_" + fs::path(name).stem().string();
	for (const auto& a : extra)
		for (char ch : a)
			tag += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
	const std::string dir = freshDir("explore_" + tag.substr(0, 200));
	if (outDir)
		*outDir = dir + "/out";
	std::string cmd =
	    shellQuote(exploreApp()) + " --quiet --no-camera --world " +
	    shellQuote(world(name)) + " --out " + shellQuote(dir + "/out");
	bool limit = false;
	for (const auto& a : extra)
	{
		cmd += " " + shellQuote(a);
		limit |= a == "--max-time";
	}
	if (!limit)
		cmd += " --max-time 600";
	const auto r = runShell(cmd, dir);
	if (expectCode >= 0)  // -1: either 0 (complete) or 2 (not complete)
		EXPECT_EQ(r.exitCode, expectCode) << name << ": " << r.err;
	else
		EXPECT_TRUE(r.exitCode == 0 || r.exitCode == 2)
		    << name << ": " << r.err;
	for (const auto& f :
	     {"explore.rawlog", "ground_truth.json", "map.gvgmap", "map.json",
	      "map.graph", "map.3Dscene", "map.png", "coverage.png", "report.json"})
		EXPECT_TRUE(fs::exists(dir + "/out/" + f))
		    << name << ": " << f << " missing";
	return nlohmann::json::parse(readText(dir + "/out/report.json"));
}
void expectPerfect(const nlohmann::json& r, const std::string& what)
{
	EXPECT_TRUE(r["complete"].get<bool>()) << what;
	EXPECT_EQ(r["remaining_paths"].get<int>(), 0) << what;
	EXPECT_EQ(r["collisions"].get<int>(), 0) << what;
	const auto& e = r["eval"];
	EXPECT_TRUE(e["topology_equal"].get<bool>()) << what;
	EXPECT_DOUBLE_EQ(e["meet_points"]["precision"].get<double>(), 1.0) << what;
	EXPECT_DOUBLE_EQ(e["meet_points"]["recall"].get<double>(), 1.0) << what;
	EXPECT_LT(e["meet_points"]["median_error_m"].get<double>(), 0.35) << what;
	EXPECT_GT(r["coverage"].get<double>(), 0.95) << what;
}
}  // namespace

TEST(gvgmap_explore, simpleWorldsAreExploredCompletely)
{
	for (const std::string w :
	     {"straight", "l_turn", "t_junction", "crossing", "dead_end"})
		expectPerfect(explore(w, {"--seed", "1"}), w);
}

TEST(gvgmap_explore, boxInACorridorAndALoop)
{
	// The box is passed on both sides (two edges between the forks); the
	// loop closes (its first T is recognised when reached the other way).
	// Obstacle seed 5 starts by the column, facing the wall: the GVG
	// fragments of that view end in a "dead end" open to the west, which
	// is not recorded (walls must close the far side of a dead end).
	for (const std::string seed : {"2", "3", "5"})
		expectPerfect(
		    explore("obstacle", {"--seed", seed}), "obstacle " + seed);
	// Loop seed 3 reaches its first T already turning into the next
	// branch: the way it came is where its path crossed the exit circle,
	// not behind its heading (a fourth, phantom exit otherwise).
	for (const std::string seed : {"1", "2", "3"})
		expectPerfect(explore("loop", {"--seed", seed}), "loop " + seed);
}

TEST(gvgmap_explore, aBoxBlockingTheCorridorIsADeadEnd)
{
	// Figure 1 (e): a box across a 3 m corridor leaves 0.3 m either side,
	// too narrow for the robot (0.5 m). The true GVG's vertex before it,
	// equidistant to both walls and the box (1.5 m from its face), has its
	// branches into the gaps cut: a dead end. The robot must record it there
	// and not squeeze on.
	const std::string dir = freshDir("explore_blocked_world");
	const std::string yaml = dir + "/blocked.yaml";
	writeText(
	    yaml,
	    "name: blocked\n"
	    "free_point: [3, 0]\n"
	    "walls:\n"
	    "  - {points: [[0, -1.5], [24, -1.5]]}\n"
	    "  - {points: [[0, 1.5], [24, 1.5]]}\n"
	    "  - {points: [[0, -1.5], [0, 1.5]]}\n"
	    "  - {points: [[24, -1.5], [24, 1.5]]}\n"
	    "obstacles:\n"
	    "  - {type: box, center: [12, 0], size: [0.8, 2.4], height: 1.0}\n");
	for (const std::string seed : {"1", "2", "5"})
	{
		std::string out;
		expectPerfect(
		    explore(yaml, {"--seed", seed}, 0, &out), "blocked " + seed);
		const auto map = nlohmann::json::parse(readText(out + "/map.json"));
		int deadEndsBeforeTheBox = 0;
		for (const auto& n : map["nodes"])
		{
			const double x = n["pose"]["x"].get<double>();
			EXPECT_LT(x, 10.5) << "blocked " << seed << ": a node past the box";
			deadEndsBeforeTheBox +=
			    n["type"] == "dead_end" && std::abs(x - 10.1) < 0.2 ? 1 : 0;
		}
		EXPECT_EQ(deadEndsBeforeTheBox, 1) << "blocked " << seed;
	}
}

TEST(gvgmap_explore, nineLookAlikeCrossings)
{
	// grid3x3: 21 meet-points, 24 edges, 4 loops; re-visits must be
	// recognised and the drift kept under 0.5 m (walls give the heading).
	expectPerfect(
	    explore("grid3x3", {"--seed", "2", "--max-time", "900"}),
	    "grid3x3 seed 2");
}

TEST(gvgmap_explore, hallwayIsRecordedAsOneOpenSpace)
{
	// The 12 x 10 m hall, [0,12]x[0,10], with three 2 m corridors: its
	// extent is the seen free space where a 2 m disc fits, 120 m^2 minus
	// the rounded corners (4 x 0.86 m^2).
	std::string out;
	const auto r = explore("hallway", {"--seed", "2"}, 0, &out);
	expectPerfect(r, "hallway seed 2");
	const auto m = nlohmann::json::parse(readText(out + "/map.json"));
	ASSERT_EQ(m["open_spaces"].size(), 1u);
	const auto& os = m["open_spaces"][0];
	EXPECT_GT(os["area_m2"].get<double>(), 112.0);  // measured: 115.7
	EXPECT_LT(os["area_m2"].get<double>(), 120.0);
	EXPECT_TRUE(os["holes"].empty());
	double minX = 1e9, maxX = -1e9, minY = 1e9, maxY = -1e9;
	for (const auto& p : os["outline"])
	{
		minX = std::min(minX, p[0].get<double>());
		maxX = std::max(maxX, p[0].get<double>());
		minY = std::min(minY, p[1].get<double>());
		maxY = std::max(maxY, p[1].get<double>());
	}
	EXPECT_NEAR(minX, 0.0, 0.3);
	EXPECT_NEAR(minY, 0.0, 0.3);
	EXPECT_NEAR(maxY, 10.0, 0.3);
	EXPECT_NEAR(maxX, 12.0, 0.3);  // no corridor in it
	// Its node: the one open_space meet-point, in the middle of the hall.
	const auto id = os["nodes"][0].get<int>();
	ASSERT_EQ(os["nodes"].size(), 1u);
	const auto& n = m["nodes"][id];
	EXPECT_EQ(n["type"], "open_space");
	EXPECT_EQ(n["open_space"].get<int>(), 0);
	EXPECT_NEAR(n["pose"]["x"].get<double>(), 6.0, 0.2);
	EXPECT_NEAR(n["pose"]["y"].get<double>(), 5.0, 0.2);

	// Seed 4 sees a fourth, southern exit of the hall that is no branch:
	// set off through twice, the GVG leads elsewhere; with the hall seen
	// whole (no frontier) and no corridor that way, it is dropped.
	std::string out4;
	expectPerfect(explore("hallway", {"--seed", "4"}, 0, &out4), "hallway 4");
	const auto m4 = nlohmann::json::parse(readText(out4 + "/map.json"));
	for (const auto& node : m4["nodes"])
		if (node["type"] == "open_space")
			EXPECT_EQ(node["degree"].get<int>(), 3);
}

TEST(gvgmap_explore, officeRoomsAndADoorLeaf)
{
	// Ten rooms off a corridor. Behind the open leaf of one door lies a
	// pocket: the true GVG goes round the leaf to a dead end there, not to
	// the room's centre. A 180 deg laser sees the pocket only after the
	// robot turns round at the centre (0/5 runs exact without the look).
	for (const std::string seed : {"1", "2", "3", "4", "5"})
		expectPerfect(explore("office", {"--seed", seed}), "office " + seed);
}

TEST(gvgmap_explore, realBuildingMaps)
{
	// Floors just below what it does today, so that regressions show
	// (README, Results); the issue's targets per seed are in
	// buildingMapsMeetTheIssueTargetsOnSeedsOneToFive.
	const std::string maps = buildingMaps();
	if (maps.empty())
		GTEST_SKIP() << kNoBuildingMaps;
	// Freiburg 079: the mean of three seeds. Each must pass the 0.85 m west
	// door (seed 2 did not before the robot, blocked by its post, first
	// steered back onto the GVG).
	// The T junctions of two pairs of doors offset across the corridor
	// (x = 17.01 and 17.68; 24.23 and 24.83) and the one 1 m before the
	// first pair (x = 16.03) are five nodes: the local GVG merges each pair
	// into one crossing, whose two vertices the robot records as two
	// junctions (each pair was one node, and the T at 16.03 matched it, on
	// every seed before).
	// The corridor's west end bends south beside a pocket: a bend in the
	// truth. Seed 3 drove into the pocket and came out by the way south, a
	// third exit (isSpur() drops it now).
	double fp = 0, fr = 0;
	int pairJunctions = 0, westEndJunctions = 0;
	for (const std::string seed : {"1", "2", "3"})
	{
		std::string out;
		const auto f = explore(
		    maps + "Freiburg79_scan.png",
		    {"--resolution", "0.05", "--max-time", "2400", "--seed", seed}, -1,
		    &out);
		const auto map = nlohmann::json::parse(readText(out + "/map.json"));
		for (const auto& [tx, ty] :
		     {std::pair{16.03, 11.59},
		      {17.01, 11.47},
		      {17.68, 11.54},
		      {24.23, 11.41},
		      {24.83, 11.49}})
			pairJunctions += nearestJunction(map, tx, ty) < 0.5 ? 1 : 0;
		westEndJunctions += nearestJunction(map, 6.1, 11.4) < 0.8 ? 1 : 0;
		// The room north of (32.7, 11.5): on seed 2 the look from its door
		// took the way in's end for a dead end and went on to the west end;
		// the look there sees the junction (wayInJunction()). Measured:
		// 0.05-0.08 m on all three (missed on seed 2 before).
		EXPECT_LT(nearestJunction(map, 32.73, 14.70), 0.3) << "seed " << seed;
		EXPECT_EQ(f["collisions"].get<int>(), 0) << "seed " << seed;
		EXPECT_TRUE(f["complete"].get<bool>()) << "seed " << seed;
		EXPECT_GT(f["coverage"].get<double>(), 0.97)  // measured: 1.00
		    << "seed " << seed;
		fp += f["eval"]["junctions"]["precision"].get<double>() / 3;
		fr += f["eval"]["junctions"]["recall"].get<double>() / 3;
	}
	EXPECT_GE(fp, 0.95);  // measured: 1.00
	EXPECT_GE(fr, 0.97);  // measured: 1.00 (0.94 before the seen junctions)
	EXPECT_EQ(westEndJunctions, 0);
	// of 15; measured: 15 (seed 2 missed the T at 16.03, taken for the pair's
	// node 1.2 m away, before the junctions seen but not recorded were
	// added at the end)
	EXPECT_GE(pairJunctions, 14);
	{
		// Seed 9 starts in the room south of (32.7, 11.5): the robot's first
		// meet-point is the room's vertex, with the way it came in as a third
		// exit. It leaves by that exit later and comes back through it
		// having reached nothing: dropped, so the vertex is no junction (a
		// false one on seeds 9, 16, 21 and 30 of 30 before).
		std::string out;
		const auto f9 = explore(
		    maps + "Freiburg79_scan.png",
		    {"--resolution", "0.05", "--max-time", "2400", "--seed", "9"}, -1,
		    &out);
		const auto map = nlohmann::json::parse(readText(out + "/map.json"));
		EXPECT_GT(nearestJunction(map, 32.78, 7.54), 1.0);  // measured: 3.9
		EXPECT_TRUE(f9["complete"].get<bool>());
		EXPECT_EQ(f9["collisions"].get<int>(), 0);
		EXPECT_EQ(f9["eval"]["junctions"]["precision"].get<double>(), 1.0);
	}
	{
		// Seed 28: a look round that found the GVG going on to a farther end
		// left its flag set until the robot left a node, and the next room's
		// end (south of (20.7, 11.3)) was not looked round at: junction
		// recall 0.82 before every room end was looked round at.
		const auto f28 = explore(
		    maps + "Freiburg79_scan.png",
		    {"--resolution", "0.05", "--max-time", "2400", "--seed", "28"}, -1);
		EXPECT_TRUE(f28["complete"].get<bool>());
		EXPECT_EQ(f28["collisions"].get<int>(), 0);
		EXPECT_GE(  // measured: 1.00
		    f28["eval"]["junctions"]["recall"].get<double>(), 0.95);
	}
	{
		// Seed 5 ends in a room whose door leaves less clearance in the
		// seen-space grid than the robot had coming in: it must still plan
		// its way out to the last frontiers (two rooms in the south-west,
		// coverage 0.93 when it stopped there).
		std::string out;
		const auto f5 = explore(
		    maps + "Freiburg79_scan.png",
		    {"--resolution", "0.05", "--max-time", "2400", "--seed", "5"}, -1,
		    &out);
		EXPECT_TRUE(f5["complete"].get<bool>());
		EXPECT_EQ(f5["collisions"].get<int>(), 0);
		const double coverage = f5["coverage"].get<double>();
		EXPECT_GT(coverage, 0.97);  // measured: 0.999
		// coverage.png: reachable cells seen (green) and unseen (red) give
		// the same ratio.
		const cv::Mat3b img = cv::imread(out + "/coverage.png");
		ASSERT_FALSE(img.empty());
		int seen = 0, unseen = 0;
		for (const auto& px : img)
		{
			seen += px == cv::Vec3b(150, 230, 150) ? 1 : 0;
			unseen += px == cv::Vec3b(40, 40, 230) ? 1 : 0;
		}
		ASSERT_GT(seen + unseen, 100000);  // 0.05 m cells of a 36 x 14 m floor
		EXPECT_NEAR(
		    static_cast<double>(seen) / (seen + unseen), coverage, 1e-9);
	}

	// Intel: the mean of three seeds (single runs swing with the start).
	double p = 0, r = 0, corridorRecall = 0;
	int complete = 0, roomJunctions = 0, offCentreJunctions = 0,
	    closeJunctions = 0;
	for (const std::string seed : {"1", "2", "3"})
	{
		std::string out;
		const auto in = explore(
		    maps + "lab_intel.png",
		    {"--resolution", "0.05", "--max-time", "2400", "--seed", seed}, -1,
		    &out);
		// Three rooms entered from their long side: their true junctions,
		// where the way in meets the room's axis, are nodes (each was a dead
		// end about 1 m short of it on nearly every seed before the look
		// round looked for the axis's ends).
		const auto map = nlohmann::json::parse(readText(out + "/map.json"));
		for (const auto& [tx, ty] :
		     {std::pair{4.97, 24.83}, {31.78, 3.60}, {25.12, 3.60}})
			roomJunctions += nearestJunction(map, tx, ty) < 0.5 ? 1 : 0;
		// Two rooms whose door is off the middle of the long side: the robot
		// goes to the nearer end; the junction is where the look round saw
		// the way in meet the axis (it was missed on every seed before).
		for (const auto& [tx, ty] : {std::pair{33.93, 9.18}, {11.10, 32.60}})
			offCentreJunctions += nearestJunction(map, tx, ty) < 0.5 ? 1 : 0;
		// Each of these junctions has the way in as an exit, not a second
		// way to the room's end the robot looked round from (1 deg apart at
		// (11.1, 32.6) before; measured now: 72 deg or more).
		for (const auto& [tx, ty] :
		     {std::pair{4.97, 24.83},
		      {31.78, 3.60},
		      {25.12, 3.60},
		      {33.93, 9.18},
		      {11.10, 32.60}})
			EXPECT_GT(minExitSeparation(map, tx, ty), 60.0)
			    << "seed " << seed << " at " << tx << ", " << ty;
		// Two pairs of junctions 0.6 and 1.2 m apart, one node each before
		// the junctions seen but not recorded were added at the end.
		for (const auto& [tx, ty] :
		     {std::pair{28.18, 28.80},
		      {29.10, 28.05},
		      {14.08, 10.18},
		      {13.76, 9.68}})
			closeJunctions += nearestJunction(map, tx, ty) < 0.5 ? 1 : 0;
		EXPECT_EQ(in["collisions"].get<int>(), 0) << "seed " << seed;
		complete += in["complete"].get<bool>() ? 1 : 0;
		EXPECT_GT(in["coverage"].get<double>(), 0.95) << "seed " << seed;
		p += in["eval"]["junctions"]["precision"].get<double>() / 3;
		r += in["eval"]["junctions"]["recall"].get<double>() / 3;
		corridorRecall +=
		    in["eval"]["corridor_junctions"]["recall"].get<double>() / 3;
	}
	// Every exit explored (seeds 1-10 at 2400 s: 10/10, README). Seed 2
	// needs the rule for exits given up that lead straight to a known node
	// (two nodes of one open space): it kept one such exit without it.
	EXPECT_EQ(complete, 3);
	// measured: 0.98 (0.95 before the junction nodes beside one seen
	// far more often were merged into it)
	EXPECT_GE(p, 0.95);
	EXPECT_GE(r, 0.85);  // measured: 0.90 (0.75 before the seen junctions)
	// The true junctions outside halls and rooms' open spaces
	EXPECT_GE(corridorRecall, 0.93);   // measured: 0.97 (0.84 before)
	EXPECT_GE(closeJunctions, 8);      // of 12; measured: 10 (5 before)
	EXPECT_GE(offCentreJunctions, 3);  // of 6; measured: 5 (0.02-0.47 m)
	// Of the 9 room junctions, within 0.5 m: measured 9.
	EXPECT_GE(roomJunctions, 7);
	// Seed 7 starts in a room whose corners are spurs: the robot must come
	// back to its first node and go on (it toured the room for 2400 s,
	// coverage 0.08, when the node just left was never detected again).
	// Seed 9 gives up the only edge of its start node: the exit left there
	// is driven to over the seen space (it was left unexplored before).
	for (const std::string seed : {"7", "9"})
	{
		const auto in = explore(
		    maps + "lab_intel.png",
		    {"--resolution", "0.05", "--max-time", "2400", "--seed", seed}, -1);
		EXPECT_TRUE(in["complete"].get<bool>()) << "seed " << seed;
		EXPECT_GT(in["coverage"].get<double>(), 0.95)  // measured: 1.00
		    << "seed " << seed;
		EXPECT_EQ(in["collisions"].get<int>(), 0) << "seed " << seed;
	}

	// Clutter: no collision, nearly all of the floor covered, and every run
	// complete. These runs swing with any change at the rounding level: the
	// coverage has floors, not values. A robot pinned between chair legs
	// escapes by gradient ascent (seeds 6 and 8 of 10 were trapped early
	// without it, coverage 0.41 and 0.44); one in a passage between a wall
	// and a row of table legs plans its way out over any free cell (seeds 2
	// and 3 stopped there with 5 exits left without it). Seed 3 gives up
	// every frontier while pinned among chairs: from elsewhere they are
	// planned again (it stopped at 0.76 coverage before). Seeds 1 and 4
	// keep an exit they could not follow whose way leads over the seen
	// space to a known node 3.4 m on (a chair leg on the straight line):
	// explored. Seed 5, with offset-door pairs split on a quarter of the
	// views, was trapped among table legs with every path out blocked and
	// stopped at 0.79 coverage, until a robot stuck on an edge drove back
	// to the node it left over its own trail. They end at 4056-6189 s
	// (8000 s: the default 10000 costs test time only when a run fails).
	double furnitureCoverage = 0;
	for (const std::string seed : {"1", "2", "3", "4", "5"})
	{
		const auto fu = explore(
		    maps + "lab_intel_furnitures.png",
		    {"--resolution", "0.05", "--max-time", "8000", "--seed", seed}, -1);
		EXPECT_EQ(fu["collisions"].get<int>(), 0) << "seed " << seed;
		EXPECT_TRUE(fu["complete"].get<bool>()) << "seed " << seed;
		// measured: 1.000, 0.999, 0.985, 0.990, 1.000
		EXPECT_GT(fu["coverage"].get<double>(), 0.95) << "seed " << seed;
		furnitureCoverage += fu["coverage"].get<double>() / 5;
	}
	EXPECT_GT(furnitureCoverage, 0.98);  // measured: 0.995
}

TEST(gvgmap_explore, buildingMapsMeetTheIssueTargetsOnSeedsOneToFive)
{
	// Issue #4's targets on the two real building maps, with the default
	// sensor and odometry noise, on each of seeds 1-5: complete, no
	// collision, >= 95 % of the reachable floor seen, junction precision and
	// corridor-junction recall >= 0.95 within 0.5 m (the recall over all
	// true junctions, the open-space vertices in Intel's halls and rooms
	// included, is 0.88-0.94 there: README, Exploration). Seeds 11 and 21 of
	// Intel do not (README, open points).
	const std::string maps = buildingMaps();
	if (maps.empty())
		GTEST_SKIP() << kNoBuildingMaps;
	for (const std::string map : {"Freiburg79_scan.png", "lab_intel.png"})
		for (const std::string seed : {"1", "2", "3", "4", "5"})
		{
			const auto r = explore(
			    maps + map,
			    {"--resolution", "0.05", "--max-time", "2400", "--seed", seed},
			    -1);
			const std::string run = map + " seed " + seed;
			EXPECT_TRUE(r["complete"].get<bool>()) << run;
			EXPECT_EQ(r["collisions"].get<int>(), 0) << run;
			EXPECT_GE(r["coverage"].get<double>(), 0.95) << run;
			// measured: 1.00 on Freiburg 079; 0.97-1.00 on Intel
			EXPECT_GE(r["eval"]["junctions"]["precision"].get<double>(), 0.95)
			    << run;
			// measured: 1.00 on Freiburg 079; 0.96-1.00 on Intel
			EXPECT_GE(
			    r["eval"]["corridor_junctions"]["recall"].get<double>(), 0.95)
			    << run;
		}
}

// gvgmap-build on what the explorer recorded in a whole building (Intel,
// default odometry noise): the robot's raw odometry, ICP every 0.3 m and
// the walls' heading, no re-localisation. Measured 2026-12-24 (fifth
// session): junction precision / recall 0.74 / 0.85 (seed 1) and 0.83 /
// 0.88 (seed 2), 0.60 / 0.91 and 0.58 / 0.88 before junctions needed three
// exits the seen walls do not close ([gvg_builder] closed_exit_reach); 0.17 /
// 0.33 and 0.09 / 0.18 before ICP paired every point, for 200 iterations
// and within a fixed distance (its heading erred by +0.084 deg a match on
// Freiburg 079: 85 deg over a run; now +0.024) and before re-visits
// stopped rotating the heading by the exits' alignment.
TEST(gvgmap_explore, gvgmapBuildMapsAWholeBuildingExploration)
{
	const std::string maps = buildingMaps();
	if (maps.empty())
		GTEST_SKIP() << kNoBuildingMaps;
	const std::vector<std::tuple<std::string, double, double>> floors = {
	    {"1", 0.65, 0.8}, {"2", 0.7, 0.8}};
	for (const auto& [seed, minPrecision, minRecall] : floors)
	{
		std::string out;
		explore(
		    maps + "lab_intel.png",
		    {"--resolution", "0.05", "--max-time", "2400", "--seed", seed}, -1,
		    &out);
		const auto ev = buildAndScore(out);
		ASSERT_FALSE(ev.is_null()) << "seed " << seed;
		const auto& j = ev["junctions"];
		EXPECT_GE(j["precision"].get<double>(), minPrecision)
		    << "seed " << seed;
		EXPECT_GE(j["recall"].get<double>(), minRecall) << "seed " << seed;
		// Every meet-point, the rooms' dead ends too (measured 0.71 / 0.66
		// and 0.77 / 0.66; 0.65 / 0.69 and 0.63 / 0.61 before the closed
		// exits, 0.63-0.66 / 0.53 without dead-end nodes).
		const auto& all = ev["meet_points"];
		EXPECT_GE(all["precision"].get<double>(), 0.65) << "seed " << seed;
		EXPECT_GE(all["recall"].get<double>(), 0.6) << "seed " << seed;
	}
}

TEST(gvgmap_explore, gvgmapBuildMapsSmallWorldExplorationsExactly)
{
	// gvgmap-build on the explorer's recordings (raw odometry, ICP and the
	// walls' heading): every meet-point, dead ends included, and the true
	// topology (dead ends are leaves of the junction they hang from). The
	// obstacle world's column made two false junctions until the seen
	// walls closed the way into its shadow.
	for (const std::string w :
	     {"straight", "l_turn", "t_junction", "dead_end", "crossing", "hallway",
	      "loop", "obstacle"})
	{
		std::string out;
		explore(w, {"--seed", "1"}, -1, &out);
		const auto ev = buildAndScore(out);
		ASSERT_FALSE(ev.is_null()) << w;
		EXPECT_DOUBLE_EQ(ev["meet_points"]["precision"].get<double>(), 1.0)
		    << w;
		EXPECT_DOUBLE_EQ(ev["meet_points"]["recall"].get<double>(), 1.0) << w;
		EXPECT_TRUE(ev["topology_equal"].get<bool>()) << w;
	}
}

TEST(gvgmap_explore, otherSeedsAndAStartFacingAWall)
{
	for (const std::string w : {"t_junction", "crossing"})
		for (const std::string seed : {"2", "4"})
			expectPerfect(explore(w, {"--seed", seed}), w + " seed " + seed);
	// Seed 5 records the crossing's south exit 50 deg off: set off through
	// twice, the robot went east; tried again over the seen free space
	// along the corridor found near it, the branch is explored.
	expectPerfect(explore("crossing", {"--seed", "5"}), "crossing seed 5");
	// The shipped ini holds the defaults: the same run.
	const auto a = explore("l_turn", {"--seed", "2"});
	const auto b = explore(
	    "l_turn",
	    {"--seed", "2", "--config",
	     std::string(GVGMAP_SOURCE_DIR) + "/config-ini/gvgmap-explore.ini"});
	EXPECT_EQ(a["distance_m"].get<double>(), b["distance_m"].get<double>());
	EXPECT_EQ(a["eval"].dump(), b["eval"].dump());
	// Off the GVG, 0.35 m from a wall and facing it: gradient ascent first.
	const auto r = explore("straight", {"--start", "10,-0.6,-1.5"});
	expectPerfect(r, "straight from a wall");
	EXPECT_NEAR(r["start"][1].get<double>(), -0.6, 1e-9);
}

TEST(gvgmap_explore, badInputAndIncompleteRuns)
{
	const std::string dir = freshDir("explore_bad");
	auto r = runShell(
	    shellQuote(exploreApp()) + " --world " + shellQuote(dir + "/no.yaml") +
	        " --out " + shellQuote(dir + "/o"),
	    dir);
	EXPECT_EQ(r.exitCode, 1);
	EXPECT_TRUE(contains(r.err, "no.yaml")) << r.err;
	r = runShell(
	    shellQuote(exploreApp()) + " --world " + shellQuote(world("straight")) +
	        " --out " + shellQuote(dir + "/o") + " --start 1,2 --quiet",
	    dir);
	EXPECT_EQ(r.exitCode, 1);
	EXPECT_TRUE(contains(r.err, "--start")) << r.err;
	r = runShell(shellQuote(exploreApp()) + " --bogus", dir);
	EXPECT_EQ(r.exitCode, 1);
	// A time limit too short: outputs written, exit 2, "complete": false.
	const auto rep = explore("crossing", {"--max-time", "20"}, 2);
	EXPECT_FALSE(rep["complete"].get<bool>());
	EXPECT_NEAR(rep["sim_time_s"].get<double>(), 20.0, 0.2);
}
