#include <gtest/gtest.h>
#include <gvgmap/topo/CTopoMap.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/serialization/CArchive.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "topo_test_utils.h"

using gvgmap::topo::CAnnotationGvgPath;
using gvgmap::topo::CAnnotationMeetPoint;
using gvgmap::topo::CTopoArc;
using gvgmap::topo::CTopoMap;
using gvgmap::topo::CTopoNode;
using gvgmap::topo::test::expectGraphEq;
using gvgmap::topo::test::makeGraph;

TEST(TopoMap, FromGraphToGraphRoundTrip)
{
	const auto g = makeGraph();
	const auto m = CTopoMap::fromGraph(g);
	ASSERT_EQ(m.nodes().size(), 3u);
	ASSERT_EQ(m.arcs().size(), 3u);

	// Spot checks of the mapping itself, not only of the round trip.
	const CTopoNode* n1 = m.node(1);
	ASSERT_TRUE(n1);
	EXPECT_EQ(n1->pose, g.nodes[1].mapPose);
	EXPECT_EQ(n1->label, "t_junction_left#1");
	const auto mp = n1->getAnnotation<CAnnotationMeetPoint>();
	ASSERT_TRUE(mp);
	EXPECT_EQ(mp->odomPose, g.nodes[1].pose);
	EXPECT_EQ(mp->degree, 3u);
	const CTopoArc* a2 = m.arc(2);
	ASSERT_TRUE(a2);
	EXPECT_EQ(a2->from, 2u);
	EXPECT_EQ(a2->to, 0u);
	ASSERT_TRUE(a2->getAnnotation<CAnnotationGvgPath>());
	EXPECT_TRUE(a2->getAnnotation<CAnnotationGvgPath>()->revisit);

	expectGraphEq(m.toGraph(), g);
}

// An open space shared by nodes 0 and 2: its outline is kept on both in
// their own frames and comes back in the anchor's frame.
TEST(TopoMap, OpenSpaceRoundTrip)
{
	auto g = makeGraph();
	gvgmap::gvg::TOpenSpace os;
	os.id = 0;
	os.anchor = 0;
	os.nodes = {0, 2};
	os.area = 42.5;
	os.outline = {{-1, -1}, {6, -1}, {6, 5}, {-1, 5}};
	os.holes = {{{1, 1}, {1, 2}, {2, 2}}};
	g.openSpaces = {os};
	g.nodes[0].openSpace = 0;
	g.nodes[2].openSpace = 0;
	const auto m = CTopoMap::fromGraph(g);
	const auto a2 =
	    m.node(2)->getAnnotation<gvgmap::topo::CAnnotationOpenSpace>();
	ASSERT_TRUE(a2);
	EXPECT_FALSE(
	    m.node(1)->getAnnotation<gvgmap::topo::CAnnotationOpenSpace>());
	// Node 2's copy, composed with node 2's pose, is the same polygon.
	const mrpt::poses::CPose2D p0(g.nodes[0].pose), p2(g.nodes[2].pose);
	for (size_t i = 0; i < os.outline.size(); i++)
	{
		double x0, y0, x2, y2;
		p0.composePoint(os.outline[i].x, os.outline[i].y, x0, y0);
		p2.composePoint(a2->outline[i].x, a2->outline[i].y, x2, y2);
		EXPECT_NEAR(x0, x2, 1e-9);
		EXPECT_NEAR(y0, y2, 1e-9);
	}
	const auto back = m.toGraph();
	ASSERT_EQ(back.openSpaces.size(), 1u);
	const auto& b = back.openSpaces[0];
	EXPECT_EQ(b.nodes, os.nodes);
	EXPECT_EQ(b.anchor, 0u);
	EXPECT_EQ(b.area, 42.5);
	ASSERT_EQ(b.outline.size(), 4u);
	EXPECT_NEAR(b.outline[2].x, 6, 1e-9);
	EXPECT_NEAR(b.outline[2].y, 5, 1e-9);
	ASSERT_EQ(b.holes.size(), 1u);
	EXPECT_EQ(back.nodes[0].openSpace, 0);
	EXPECT_EQ(back.nodes[1].openSpace, -1);
	EXPECT_EQ(back.nodes[2].openSpace, 0);
}

TEST(TopoMap, AddAndQuery)
{
	CTopoMap m;
	m.addNode(CTopoNode(4, "a", {0, 0, 0}));
	m.addNode(CTopoNode(9, "b", {1, 0, 0}));
	EXPECT_THROW(m.addNode(CTopoNode(4, "dup", {})), std::invalid_argument);
	m.addArc(CTopoArc(0, 4, 9, {}));
	m.addArc(CTopoArc(3, 9, 9, {}));
	EXPECT_THROW(m.addArc(CTopoArc(0, 4, 9, {})), std::invalid_argument);
	EXPECT_THROW(m.addArc(CTopoArc(1, 4, 5, {})), std::invalid_argument);
	EXPECT_EQ(m.arcsOf(4), std::vector<uint32_t>({0}));
	EXPECT_EQ(m.arcsOf(9), std::vector<uint32_t>({0, 3}));
	EXPECT_TRUE(m.arcsOf(1).empty());
	EXPECT_EQ(m.node(7), nullptr);
	EXPECT_EQ(m.arc(1), nullptr);
	m.node(9)->label = "renamed";
	EXPECT_EQ(m.node(9)->label, "renamed");
	// Ids 4 and 9 cannot index a TGvgGraph.
	EXPECT_THROW(m.toGraph(), std::runtime_error);
	m.clear();
	EXPECT_TRUE(m.nodes().empty());
	EXPECT_TRUE(m.arcs().empty());
}

TEST(TopoMap, ToGraphWithoutAnnotations)
{
	CTopoMap m;
	m.addNode(CTopoNode(0, "", {1, 2, 0.5}));
	m.addNode(CTopoNode(1, "", {4, 6, 0.0}));
	m.addArc(CTopoArc(
	    0, 0, 1, mrpt::poses::CPosePDFGaussian(mrpt::poses::CPose2D(3, 4, 0))));
	const auto g = m.toGraph();
	ASSERT_EQ(g.nodes.size(), 2u);
	EXPECT_EQ(g.nodes[0].pose, mrpt::math::TPose2D(1, 2, 0.5));
	EXPECT_EQ(g.nodes[0].mapPose, mrpt::math::TPose2D(1, 2, 0.5));
	EXPECT_EQ(g.nodes[0].type, gvgmap::laser::TMeetPointType::Unknown);
	ASSERT_EQ(g.edges.size(), 1u);
	EXPECT_DOUBLE_EQ(g.edges[0].length, 5.0);
	EXPECT_FALSE(g.edges[0].revisit);
}

using TopoMapFile = gvgmap::topo::test::TempDirTest;

TEST_F(TopoMapFile, SaveLoadRoundTrip)
{
	const auto g = makeGraph();
	const std::string file = path(CTopoMap::kDefaultFileName);
	CTopoMap::fromGraph(g).saveToFile(file);
	EXPECT_TRUE(std::filesystem::exists(file));
	EXPECT_FALSE(std::filesystem::exists(file + ".tmp"));
	{
		std::ifstream f(file, std::ios::binary);
		unsigned char magic[2] = {0, 0};
		f.read(reinterpret_cast<char*>(magic), 2);
		EXPECT_EQ(magic[0], 0x1f);  // gzip
		EXPECT_EQ(magic[1], 0x8b);
	}
	CTopoMap m;
	m.loadFromFile(file);
	expectGraphEq(m.toGraph(), g);

	// Saving over an existing map replaces it.
	auto g2 = g;
	g2.nodes.pop_back();
	g2.edges.resize(1);
	CTopoMap::fromGraph(g2).saveToFile(file);
	m.loadFromFile(file);
	EXPECT_EQ(m.nodes().size(), 2u);
	EXPECT_EQ(m.arcs().size(), 1u);
}

TEST_F(TopoMapFile, TruncatedFileThrowsNamingIt)
{
	const std::string good = path("good.gvgmap");
	CTopoMap::fromGraph(makeGraph()).saveToFile(good);
	std::string bytes;
	{
		std::ifstream f(good, std::ios::binary);
		bytes.assign(std::istreambuf_iterator<char>(f), {});
	}
	ASSERT_GT(bytes.size(), 40u);
	const std::string bad = path("truncated.gvgmap");
	{
		std::ofstream f(bad, std::ios::binary);
		f.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
	}
	CTopoMap m = CTopoMap::fromGraph(makeGraph());
	try
	{
		m.loadFromFile(bad);
		FAIL() << "no exception";
	}
	catch (const std::runtime_error& e)
	{
		const std::string msg = e.what();
		EXPECT_NE(msg.find(bad), std::string::npos) << msg;
		EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
		EXPECT_EQ(msg.find("backtrace"), std::string::npos) << msg;
		EXPECT_EQ(msg.find("===="), std::string::npos) << msg;
	}
	// Unchanged on failure.
	EXPECT_EQ(m.nodes().size(), 3u);
}

TEST_F(TopoMapFile, MissingOrForeignFileThrows)
{
	CTopoMap m;
	const std::string missing = path("nope.gvgmap");
	try
	{
		m.loadFromFile(missing);
		FAIL() << "no exception";
	}
	catch (const std::runtime_error& e)
	{
		EXPECT_NE(std::string(e.what()).find(missing), std::string::npos);
	}
	const std::string text = path("text.gvgmap");
	std::ofstream(text) << "this is not a map\n";
	EXPECT_THROW(m.loadFromFile(text), std::runtime_error);

	// Another MRPT object where a map is expected.
	CTopoNode other(1, "x", {});
	const std::string foreign = path("node.gvgmap");
	{
		mrpt::io::CFileGZOutputStream f(foreign);
		auto ar = mrpt::serialization::archiveFrom(f);
		ar << other;
	}
	try
	{
		m.loadFromFile(foreign);
		FAIL() << "no exception";
	}
	catch (const std::runtime_error& e)
	{
		const std::string msg = e.what();
		EXPECT_NE(msg.find(foreign), std::string::npos) << msg;
		EXPECT_NE(msg.find("gvgmap::topo::CTopoNode"), std::string::npos)
		    << msg;
		EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
	}

	// Saving into a missing directory fails and names the file.
	const std::string nodir = path("no/such/dir/map.gvgmap");
	try
	{
		m.saveToFile(nodir);
		FAIL() << "no exception";
	}
	catch (const std::runtime_error& e)
	{
		EXPECT_NE(std::string(e.what()).find(nodir), std::string::npos);
	}
}
