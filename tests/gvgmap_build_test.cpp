/* gvgmap-build end to end on the MRPT SENA corridor loop: every output
 * exists, agrees with the others and loads with the stock MRPT readers. */
#include <gtest/gtest.h>
#include <gvgmap/obs/CInputReader.h>
#include <gvgmap/obs/CObservationGvgMeetPoint.h>
#include <gvgmap/obs/CObservationGvgScanFeatures.h>
#include <gvgmap/obs/registerClasses.h>
#include <gvgmap/topo/CTopoMap.h>
#include <gvgmap/topo/registerAllClasses.h>
#include <mrpt/graphs/CNetworkOfPoses.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/opengl/COpenGLScene.h>
#include <mrpt/opengl/CPointCloud.h>
#include <mrpt/opengl/CSphere.h>

#include <unistd.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>
#include <set>

#include "gvgmap_test_helpers.h"

using namespace gvgmap::test;

namespace
{
constexpr size_t kSenaScans = 225;

/** One gvgmap-build run on SENA shared by the tests of the suite. */
class SenaBuild : public ::testing::Test
{
protected:
	static void SetUpTestSuite()
	{
		gvgmap::obs::registerAllClasses();
		gvgmap::topo::registerAllClasses();
		if (!fs::exists(senaRawlog()))
			return;
		// One folder per process: ctest runs each test in its own process,
		// possibly in parallel, and every one repeats this set-up.
		s_root = freshDir("gvgmap_build_sena." + std::to_string(::getpid()));
		s_out = s_root + "/out";
		s_run = buildMap(senaRawlog(), s_out);
		s_report = readText(s_out + "/report.json");
	}

	static void TearDownTestSuite()
	{
		// Kept for inspection when something failed.
		const auto* suite =
		    ::testing::UnitTest::GetInstance()->current_test_suite();
		std::error_code ec;
		if (!s_root.empty() && suite && !suite->Failed())
			fs::remove_all(s_root, ec);
	}

	void SetUp() override
	{
		if (!fs::exists(senaRawlog()))
			GTEST_SKIP() << senaRawlog()
			             << " not found (Debian package mrpt-common): SENA "
			                "end-to-end test skipped";
	}

	static size_t reportCount(const char* key)
	{
		const auto v = jsonNumber(s_report, key);
		EXPECT_TRUE(v) << "report.json has no number \"" << key << "\"";
		return v ? static_cast<size_t>(*v) : 0;
	}

	static inline std::string s_root, s_out, s_report;
	static inline TRun s_run;
};
}  // namespace

TEST_F(SenaBuild, exitsZeroAndWritesEveryOutput)
{
	EXPECT_EQ(s_run.exitCode, 0) << s_run.err;
	EXPECT_EQ(s_run.signal, 0) << "killed by signal " << s_run.signal;
	EXPECT_EQ(s_run.err, "") << "--quiet run wrote to stderr";
	for (const auto& name : outputNames())
	{
		const std::string f = s_out + "/" + name;
		ASSERT_TRUE(fs::exists(f)) << f;
		EXPECT_GT(fs::file_size(f), 0u) << f;
	}
	EXPECT_TRUE(tmpFilesIn(s_out).empty())
	    << "left over: " << ::testing::PrintToString(tmpFilesIn(s_out));
}

TEST_F(SenaBuild, reportCountsAreConsistent)
{
	ASSERT_TRUE(jsonLooksComplete(s_report)) << s_report;
	EXPECT_EQ(jsonString(s_report, "input"), senaRawlog());
	EXPECT_EQ(jsonString(s_report, "format"), std::string("rawlog"));
	EXPECT_EQ(jsonBool(s_report, "partial"), false);
	EXPECT_EQ(jsonString(s_report, "error"), std::string(""));
	EXPECT_EQ(reportCount("scans"), kSenaScans);
	EXPECT_EQ(reportCount("objects"), kSenaScans);  // one scan per frame
	EXPECT_EQ(reportCount("empty_scans"), 0u);
	EXPECT_EQ(reportCount("warning_count"), 0u);
	EXPECT_EQ(jsonStringArray(s_report, "warnings")->size(), 0u);
	const auto us = jsonNumber(s_report, "laser_us_per_scan_median");
	ASSERT_TRUE(us);
	EXPECT_GT(*us, 0.0);
	EXPECT_LT(*us, 1e6);  // well under a second per scan
	EXPECT_GT(*jsonNumber(s_report, "wall_time_s"), 0.0);
	// The local GVG is recomputed after 0.1 m or 5 deg: measured on 205 of
	// SENA's 225 scans.
	const auto gvgFraction = jsonNumber(s_report, "local_gvg_fraction");
	ASSERT_TRUE(gvgFraction);
	EXPECT_NEAR(*gvgFraction, 205.0 / kSenaScans, 0.03);

	const size_t nodes = reportCount("nodes");
	EXPECT_GE(nodes, 2u);
	EXPECT_LE(reportCount("junctions") + reportCount("dead_ends"), nodes);
	EXPECT_GE(reportCount("edges"), 1u);
}

TEST_F(SenaBuild, mapJsonAndMapGvgmapAgreeWithTheReport)
{
	const size_t nodes = reportCount("nodes"), edges = reportCount("edges");
	const std::string json = readText(s_out + "/map.json");
	ASSERT_TRUE(jsonLooksComplete(json));
	// Every node has exactly one "odom_pose", every edge one "rel_pose":
	EXPECT_EQ(countOf(json, "\"odom_pose\""), nodes);
	EXPECT_EQ(countOf(json, "\"rel_pose\""), edges);
	EXPECT_EQ(countOf(json, "nan"), 0u) << "non-finite numbers in map.json";

	gvgmap::topo::CTopoMap map;
	ASSERT_NO_THROW(map.loadFromFile(s_out + "/map.gvgmap"));
	EXPECT_EQ(map.nodes().size(), nodes);
	EXPECT_EQ(map.arcs().size(), edges);
	// Ids 0..N-1, as toGraph() requires:
	const auto g = map.toGraph();
	EXPECT_EQ(g.nodes.size(), nodes);
	EXPECT_EQ(g.edges.size(), edges);
	size_t degreeSum = 0;
	for (const auto& n : g.nodes)
		degreeSum += n.degree;
	// Each GVG edge uses one exit at both ends, unexplored exits none.
	EXPECT_GE(degreeSum, 2 * edges);
	for (const auto& e : g.edges)
	{
		EXPECT_LT(e.from, nodes);
		EXPECT_LT(e.to, nodes);
		EXPECT_GT(e.length, 0.0) << "edge " << e.id;
	}
}

TEST_F(SenaBuild, theHallIsOneOpenSpaceAroundTheCentralBlock)
{
	// SENA's corridors are a hall 8-10 m wide round a central block: every
	// meet-point is open_space, and all share one open space with the block
	// as a hole (outlines in map.gvgmap, map frame in map.json).
	gvgmap::topo::CTopoMap map;
	ASSERT_NO_THROW(map.loadFromFile(s_out + "/map.gvgmap"));
	const auto g = map.toGraph();
	ASSERT_EQ(g.openSpaces.size(), 1u);
	const auto& os = g.openSpaces[0];
	EXPECT_EQ(os.nodes.size(), g.nodes.size());
	for (const auto& n : g.nodes)
		EXPECT_EQ(n.openSpace, 0) << "node " << n.id;
	EXPECT_GT(os.area, 700.0);  // measured: 835 m^2
	EXPECT_LT(os.area, 950.0);
	ASSERT_GE(os.holes.size(), 1u);
	// The largest hole is the central block as seen from the hall
	// (shoelace area of its outline).
	double block = 0;
	for (const auto& h : os.holes)
	{
		double a = 0;
		for (size_t i = 0, j = h.size() - 1; i < h.size(); j = i++)
			a += h[j].x * h[i].y - h[i].x * h[j].y;
		block = std::max(block, std::abs(a) / 2);
	}
	EXPECT_GT(block, 80.0);  // measured: 118.7 m^2
	EXPECT_LT(block, 160.0);
	const std::string json = readText(s_out + "/map.json");
	EXPECT_EQ(countOf(json, "\"open_space\": 0"), g.nodes.size());
	EXPECT_EQ(countOf(json, "\"area_m2\""), 1u);
}

TEST_F(SenaBuild, mapGraphLoadsAsMrptPoseGraph)
{
	const std::string file = s_out + "/map.graph";
	mrpt::graphs::CNetworkOfPoses2D pg;
	ASSERT_NO_THROW(pg.loadFromTextFile(file, false /*keep dup. edges*/));
	EXPECT_EQ(pg.nodes.size(), reportCount("nodes"));
	// Every GVG edge is a pose constraint (revisits included):
	EXPECT_EQ(pg.edges.size(), reportCount("edges"));

	// By default MRPT fuses parallel edges (graph-slam does too): a re-visit
	// edge joining the same two nodes as an earlier edge is dropped then.
	std::set<std::pair<uint32_t, uint32_t>> pairs;
	gvgmap::topo::CTopoMap map;
	map.loadFromFile(s_out + "/map.gvgmap");
	for (const auto& e : map.toGraph().edges)
		pairs.emplace(std::min(e.from, e.to), std::max(e.from, e.to));
	mrpt::graphs::CNetworkOfPoses2D fused;
	ASSERT_NO_THROW(fused.loadFromTextFile(file));
	EXPECT_EQ(fused.nodes.size(), reportCount("nodes"));
	EXPECT_EQ(fused.edges.size(), pairs.size());
}

TEST_F(SenaBuild, map3DsceneLoadsWithScanPointsAndNodes)
{
	mrpt::opengl::COpenGLScene scene;
	ASSERT_TRUE(scene.loadFromFile(s_out + "/map.3Dscene"));
	const auto pc =
	    scene.getByClass<mrpt::opengl::CPointCloud>();  // "scan_points"
	ASSERT_TRUE(pc);
	EXPECT_EQ(pc->getName(), "scan_points");
	EXPECT_GT(pc->size(), 1000u);
	const size_t nodes = reportCount("nodes");
	for (size_t i = 0; i < nodes; i++)
	{
		const auto o = scene.getByName("N" + std::to_string(i));
		EXPECT_TRUE(o && std::dynamic_pointer_cast<mrpt::opengl::CSphere>(o))
		    << "no sphere N" << i;
	}
	EXPECT_FALSE(scene.getByName("N" + std::to_string(nodes)));
}

TEST_F(SenaBuild, mapPngIsAReadableImage)
{
	const cv::Mat img = cv::imread(s_out + "/map.png", cv::IMREAD_COLOR);
	ASSERT_FALSE(img.empty());
	EXPECT_GE(img.cols, 200);
	EXPECT_GE(img.rows, 200);
	cv::Mat gray;
	cv::cvtColor(img, gray, cv::COLOR_BGR2GRAY);
	double lo = 0, hi = 0;
	cv::minMaxLoc(gray, &lo, &hi);
	EXPECT_LT(lo + 100, hi) << "map.png is (almost) uniform";
}

TEST_F(SenaBuild, annotatedRawlogOpensInStockRawlogEdit)
{
	if (!fs::exists("/usr/bin/rawlog-edit"))
		GTEST_SKIP() << "/usr/bin/rawlog-edit not installed (mrpt-apps)";
	const auto r = runShell(
	    "/usr/bin/rawlog-edit -p " + shellQuote(pluginPath()) + " --info -i " +
	        shellQuote(s_out + "/annotated.rawlog"),
	    s_root);
	ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
	const std::string text = r.out + r.err;
	EXPECT_FALSE(contains(text, "rror")) << text;
	// Same layout and object count as the input (449: frame + 224 pairs):
	EXPECT_TRUE(contains(text, "Overall number of objects         : 449"))
	    << text;
	EXPECT_TRUE(contains(text, "Actions/SensoryFrame format       : Yes"))
	    << text;
	EXPECT_TRUE(contains(
	    text, "All sensor labels                 : , GVG_MEETPOINT, GVG_SCAN"))
	    << text;
	// rawlog-edit --info leaves out the first frame of SENA (no action
	// before it): it counts 224 scans in the original file as well.
	auto occurs = [&](const std::string& label) -> long
	{
		const std::regex re(
		    "Sensor \\(Label/Occurs/Rate/Durat\\.\\) : +" + label +
		    " / +([0-9]+) /");
		std::smatch m;
		return std::regex_search(text, m, re) ? std::stol(m[1]) : -1;
	};
	EXPECT_EQ(occurs(""), long(kSenaScans - 1)) << text;
	EXPECT_EQ(occurs("GVG_SCAN"), long(kSenaScans - 1)) << text;
	EXPECT_EQ(
	    occurs("GVG_MEETPOINT"),
	    long(reportCount("nodes") + reportCount("revisits")))
	    << text;
}

TEST_F(SenaBuild, annotatedRawlogHoldsScansFeaturesAndMeetPoints)
{
	auto reader = gvgmap::obs::openInput(s_out + "/annotated.rawlog");
	ASSERT_TRUE(reader);
	EXPECT_EQ(reader->formatName(), "rawlog");
	size_t scans = 0, features = 0, meetPoints = 0, others = 0;
	std::set<uint32_t> ids;
	std::set<size_t> frames;  // object indices of the sensory frames
	std::string scanLabel = "(none)";
	gvgmap::obs::TInputItem it;
	while (reader->next(it))
	{
		if (it.sensoryFrame)
			frames.insert(it.objectIndex);
		if (auto s =
		        std::dynamic_pointer_cast<mrpt::obs::CObservation2DRangeScan>(
		            it.obs))
		{
			scans++;
			scanLabel = s->sensorLabel;  // SENA's laser has an empty label
		}
		else if (
		    auto f = std::dynamic_pointer_cast<
		        gvgmap::obs::CObservationGvgScanFeatures>(it.obs))
		{
			features++;
			EXPECT_EQ(f->sensorLabel, "GVG_SCAN");
			EXPECT_EQ(f->sourceSensorLabel, scanLabel);
			// Written after the scan of the same frame:
			EXPECT_EQ(it.indexInFrame, 1u);
		}
		else if (
		    auto m = std::dynamic_pointer_cast<
		        gvgmap::obs::CObservationGvgMeetPoint>(it.obs))
		{
			meetPoints++;
			ids.insert(m->meetPoint.id);
			EXPECT_EQ(m->sensorLabel, "GVG_MEETPOINT");
		}
		else
			others++;
	}
	EXPECT_FALSE(reader->partial()) << reader->error();
	EXPECT_EQ(scans, kSenaScans);
	EXPECT_EQ(features, kSenaScans);
	EXPECT_EQ(others, 0u);
	// Same layout as the input: one sensory frame per scan.
	EXPECT_EQ(frames.size(), kSenaScans);
	// One CObservationGvgMeetPoint per confirmation: each new node once,
	// each re-visit of a known node once more.
	const size_t nodes = reportCount("nodes");
	EXPECT_EQ(meetPoints, nodes + reportCount("revisits"));
	EXPECT_EQ(ids.size(), nodes);
	if (!ids.empty())
	{
		EXPECT_EQ(*ids.rbegin(), nodes - 1);
	}
}

TEST_F(SenaBuild, loopClosureRevisitsTheStartJunction)
{
	// SENA is one loop around the faculty: the robot comes back to where it
	// started, so at least one known meet-point must be recognised again.
	EXPECT_GE(reportCount("revisits"), 1u) << s_report;
}
