#include <gtest/gtest.h>
#include <gvgmap/topo/exporters.h>
#include <mrpt/graphs/CNetworkOfPoses.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>

#include "topo_test_utils.h"

using gvgmap::topo::test::makeGraph;
using TopoExport = gvgmap::topo::test::TempDirTest;

namespace
{
std::string readAll(const std::string& file)
{
	std::ifstream f(file, std::ios::binary);
	return {std::istreambuf_iterator<char>(f), {}};
}

// The text of one top-level array element: {"id": <id>, ... up to the
// matching brace (our writer puts one element per line).
std::string element(const std::string& json, const char* array, int id)
{
	const auto a = json.find(std::string("\"") + array + "\": [");
	EXPECT_NE(a, std::string::npos) << array;
	const auto b = json.find("{\"id\": " + std::to_string(id) + ",", a);
	EXPECT_NE(b, std::string::npos) << array << " " << id;
	return json.substr(b, json.find('\n', b) - b);
}

double numberAfter(const std::string& text, const std::string& key)
{
	std::smatch m;
	const std::regex re(
	    "\"" + key + "\": (-?[0-9.eE+-]+)", std::regex::ECMAScript);
	EXPECT_TRUE(std::regex_search(text, m, re)) << key << " in " << text;
	return m.empty() ? std::nan("") : std::stod(m[1]);
}
}  // namespace

TEST_F(TopoExport, JsonHasNodesEdgesAndValues)
{
	auto g = makeGraph();
	g.nodes[2].clearance = std::nan("");  // must become null
	const std::string file = path("map.json");
	gvgmap::topo::writeMapJson(g, file);
	EXPECT_FALSE(std::filesystem::exists(file + ".tmp"));
	const std::string json = readAll(file);
	EXPECT_EQ(json, gvgmap::topo::mapToJson(g));
	EXPECT_EQ(json.find("nan"), std::string::npos);
	EXPECT_EQ(json.find("-0,"), std::string::npos);  // odom y of node 0

	const std::string n1 = element(json, "nodes", 1);
	EXPECT_NE(n1.find("\"type\": \"t_junction_left\""), std::string::npos);
	EXPECT_EQ(numberAfter(n1, "degree"), 3);
	// "pose" is the map pose, "odom_pose" the odometry one.
	EXPECT_NE(
	    n1.find("\"pose\": {\"x\": 2.25, \"y\": -2.375, \"yaw\": -0.4}"),
	    std::string::npos)
	    << n1;
	EXPECT_NE(
	    n1.find("\"odom_pose\": {\"x\": 2, \"y\": -2.5, \"yaw\": 0.1}"),
	    std::string::npos)
	    << n1;
	EXPECT_EQ(numberAfter(n1, "clearance"), 1.25);
	EXPECT_EQ(numberAfter(n1, "observations"), 11);
	EXPECT_EQ(numberAfter(n1, "visits"), 1);
	EXPECT_NE(
	    n1.find("{\"bearing\": -1.5, \"explored\": true, \"edge\": 1}"),
	    std::string::npos)
	    << n1;
	EXPECT_NE(
	    n1.find("{\"bearing\": -0.75, \"explored\": false, \"edge\": -1}"),
	    std::string::npos)
	    << n1;
	EXPECT_EQ(n1.find("\"truth\""), std::string::npos);  // hasTruth false

	const std::string n0 = element(json, "nodes", 0);
	EXPECT_NE(n0.find("\"type\": \"crossing\""), std::string::npos);
	EXPECT_NE(
	    n0.find("\"truth\": {\"x\": 1.0625, \"y\": -0.0625, \"yaw\": 0.2}"),
	    std::string::npos)
	    << n0;
	EXPECT_NE(
	    element(json, "nodes", 2).find("\"clearance\": null"),
	    std::string::npos);

	const std::string e2 = element(json, "edges", 2);
	EXPECT_EQ(numberAfter(e2, "from"), 2);
	EXPECT_EQ(numberAfter(e2, "to"), 0);
	EXPECT_EQ(numberAfter(e2, "length"), 5.5);
	EXPECT_NE(e2.find("\"revisit\": true"), std::string::npos);
	EXPECT_DOUBLE_EQ(numberAfter(e2, "width_mean"), (1.5 + 3.75 + 2.0) / 3);
	EXPECT_NE(
	    e2.find("\"polyline\": [[0, 0], [1.5, 0.5], [5, -0.5]]"),
	    std::string::npos)
	    << e2;
	const std::string rel = e2.substr(e2.find("\"rel_pose\""));
	EXPECT_EQ(numberAfter(rel, "x"), 5);
	EXPECT_EQ(numberAfter(rel, "y"), -1.5);
	EXPECT_DOUBLE_EQ(numberAfter(rel, "yaw"), g.edges[2].relPose.mean.phi());
	std::smatch m;
	ASSERT_TRUE(
	    std::regex_search(rel, m, std::regex("\"cov\": \\[([^\\]]*)\\]")));
	std::vector<double> cov;
	std::stringstream ss(m[1].str());
	for (std::string tok; std::getline(ss, tok, ',');)
		cov.push_back(std::stod(tok));
	ASSERT_EQ(cov.size(), 9u);
	for (int r = 0; r < 3; r++)
		for (int c = 0; c < 3; c++)
			EXPECT_DOUBLE_EQ(cov[3 * r + c], g.edges[2].relPose.cov(r, c));
}

TEST(TopoJson, EscapingAndEmptyGraph)
{
	const gvgmap::gvg::TGvgGraph empty;
	EXPECT_EQ(
	    gvgmap::topo::mapToJson(empty),
	    "{\n  \"nodes\": [],\n  \"edges\": [],\n  \"open_spaces\": []\n}\n");
	auto g = makeGraph();
	g.edges[0].widthProfile.clear();
	g.edges[0].relPose.cov(1, 1) = std::numeric_limits<double>::infinity();
	const std::string json = gvgmap::topo::mapToJson(g);
	const std::string e0 = element(json, "edges", 0);
	EXPECT_NE(e0.find("\"width_mean\": null"), std::string::npos) << e0;
	EXPECT_EQ(e0.find("inf"), std::string::npos) << e0;
}

TEST_F(TopoExport, GraphReloadsWithMrpt)
{
	const auto g = makeGraph();
	const std::string file = path("map.graph");
	gvgmap::topo::writeMapGraph(g, file);
	EXPECT_FALSE(std::filesystem::exists(file + ".tmp"));

	mrpt::graphs::CNetworkOfPoses2DInf pg;
	pg.loadFromTextFile(file);
	ASSERT_EQ(pg.nodes.size(), 3u);
	ASSERT_EQ(pg.edges.size(), 3u);
	EXPECT_EQ(pg.root, 0u);
	for (const auto& n : g.nodes)
	{
		const auto& p = pg.nodes.at(n.id);
		EXPECT_NEAR(p.x(), n.mapPose.x, 1e-12) << n.id;
		EXPECT_NEAR(p.y(), n.mapPose.y, 1e-12) << n.id;
		EXPECT_NEAR(p.phi(), n.mapPose.phi, 1e-12) << n.id;
	}
	for (const auto& e : g.edges)
	{
		const auto it = pg.edges.find({e.from, e.to});
		ASSERT_NE(it, pg.edges.end()) << e.id;
		EXPECT_NEAR(it->second.mean.x(), e.relPose.mean.x(), 1e-12);
		EXPECT_NEAR(it->second.mean.phi(), e.relPose.mean.phi(), 1e-12);
		// Information = inverse covariance.
		const mrpt::math::CMatrixDouble33 I =
		    it->second.cov_inv * e.relPose.cov;
		for (int r = 0; r < 3; r++)
			for (int c = 0; c < 3; c++)
				EXPECT_NEAR(I(r, c), r == c ? 1.0 : 0.0, 1e-9) << e.id;
	}
}

TEST_F(TopoExport, UnwritablePathThrowsNamingIt)
{
	const std::string file = path("missing/dir/map.json");
	try
	{
		gvgmap::topo::writeMapJson(makeGraph(), file);
		FAIL() << "no exception";
	}
	catch (const std::runtime_error& e)
	{
		EXPECT_NE(std::string(e.what()).find(file), std::string::npos);
	}
	auto bad = makeGraph();
	bad.edges[0].to = 42;
	EXPECT_THROW(
	    gvgmap::topo::writeMapGraph(bad, path("bad.graph")),
	    std::runtime_error);
	EXPECT_FALSE(std::filesystem::exists(path("bad.graph")));
}

// The stock MRPT tool reads our file (the non-GUI sibling of --view).
TEST_F(TopoExport, GraphSlamToolReadsIt)
{
	if (!std::filesystem::exists("/usr/bin/graph-slam"))
		GTEST_SKIP() << "graph-slam not installed";
	const std::string file = path("map.graph");
	gvgmap::topo::writeMapGraph(makeGraph(), file);
	const std::string cmd =
	    "/usr/bin/graph-slam --2d --info -i '" + file + "' 2>&1";
	std::string out;
	if (FILE* p = ::popen(cmd.c_str(), "r"))
	{
		char buf[256];
		while (std::fgets(buf, sizeof(buf), p))
			out += buf;
		EXPECT_EQ(::pclose(p), 0) << out;
	}
	EXPECT_TRUE(std::regex_search(out, std::regex("Edge count\\s*: 3\\b")))
	    << out;
	EXPECT_TRUE(std::regex_search(
	    out, std::regex("Nodes count \\(in VERTEX2/3 entries\\)\\s*: 3\\b")))
	    << out;
}
