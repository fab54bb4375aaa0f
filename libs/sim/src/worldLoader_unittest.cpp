#include <gtest/gtest.h>
#include <gvgmap/sim/worldLoader.h>

#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/serialization/CArchive.h>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

using namespace gvgmap::sim;
namespace fs = std::filesystem;

namespace
{
std::string tmpFile(const std::string& name, const std::string& text)
{
	const fs::path p = fs::temp_directory_path() / ("gvgmap_world_" + name);
	std::ofstream(p) << text;
	return p.string();
}
double totalLength(const TWorld& w)
{
	double L = 0;
	for (const auto& s : w.walls)
		L += (s.b - s.a).norm();
	return L;
}
std::string errorOf(const std::string& file, const TWorldLoadOptions& o = {})
{
	try
	{
		loadWorld(file, o);
	}
	catch (const std::exception& e)
	{
		return e.what();
	}
	return "";
}
}  // namespace

TEST(worldLoader, yamlWallsDoorsObstaclesLandmarks)
{
	const auto f = tmpFile("a.yaml", R"(
name: test
wall_height: 2.4
walls:
  - points: [[0, 0], [10, 0], [10, 4], [0, 4]]
    closed: true
doors:
  - {id: d1, a: [3, 4], b: [4, 4], state: closed}
  - {id: d2, a: [6, 4], b: [7, 4], state: open, open_angle_deg: 90}
openings:
  - {a: [10, 1], b: [10, 3]}
obstacles:
  - {type: box, center: [5, 2], size: [1, 0.5]}
  - {type: column, center: [8, 2], radius: 0.2, sides: 8}
landmarks:
  - {id: p1, type: poster, left: [2, 0], right: [1, 0], elevation: 1.2, height: 0.6}
)");
	const TWorld w = loadWorld(f);
	EXPECT_EQ(w.name, "test");
	// Perimeter 28 m minus the 2 m opening; door d1's leaf replaces its 1 m
	// of wall; d2's 1 m leaf is swung open; box 3 m, octagon 8 x 0.153 m.
	const double octagon = 8 * 2 * 0.2 * std::sin(M_PI / 8);
	EXPECT_NEAR(totalLength(w), 28 - 2 + 3 + octagon, 1e-9);
	EXPECT_DOUBLE_EQ(w.walls.front().height, 2.4);
	// Door landmarks on both faces of each leaf, plus the poster.
	ASSERT_EQ(w.landmarks.size(), 5u);
	const TLandmark& p = w.landmarks.back();
	EXPECT_EQ(p.id, "p1");
	EXPECT_NEAR(p.width(), 1.0, 1e-12);
	// Seen from inside (y > 0) facing -y, (2,0) is on the left: normal +y.
	EXPECT_NEAR(p.normal().y, 1.0, 1e-12);
	EXPECT_NEAR(p.corners()[2].z, 1.8, 1e-12);
	// The open leaf of d2 points into the room from its hinge (6, 4) -> the
	// leaf end is (6, 5) when swung 90 deg counter-clockwise from (7, 4).
	bool leaf = false;
	for (const auto& s : w.walls)
		if (s.source == "doors[1]")
		{
			leaf = true;
			EXPECT_NEAR(s.b.x, 6.0, 1e-9);
			EXPECT_NEAR(s.b.y, 5.0, 1e-9);
		}
	EXPECT_TRUE(leaf);
}

TEST(worldLoader, errorsNameFileAndPlace)
{
	EXPECT_NE(
	    errorOf(tmpFile("b.yaml", "walls:\n  - {points: [[0, 0]]}\n"))
	        .find("gvgmap_world_b.yaml: walls[0].points: needs at least 2"),
	    std::string::npos);
	EXPECT_NE(
	    errorOf(tmpFile(
	                "c.yaml",
	                "walls:\n  - {points: [[0, 0], [1, 1]]}\n"
	                "landmarks:\n  - {id: x, type: painting, left: [0, 0], "
	                "right: [1, 1]}\n"))
	        .find("landmarks[0].type: unknown landmark type 'painting'"),
	    std::string::npos);
	EXPECT_NE(
	    errorOf("/nonexistent/w.yaml").find("/nonexistent/w.yaml: cannot open"),
	    std::string::npos);
	const std::string img =
	    (fs::temp_directory_path() / "gvgmap_world_d.png").string();
	cv::imwrite(img, cv::Mat(10, 10, CV_8UC1, cv::Scalar(255)));
	EXPECT_NE(errorOf(img).find("need --resolution"), std::string::npos);
}

TEST(worldLoader, gridWorldFrameAndExactBoundaries)
{
	// 20 x 10 pixels at 0.1 m: free everywhere but the border pixels and a
	// 2 x 2 block whose lower-left pixel is at column 5, row 6 from the top.
	cv::Mat img(10, 20, CV_8UC1, cv::Scalar(255));
	img.row(0).setTo(0);
	img.row(9).setTo(0);
	img.col(0).setTo(0);
	img.col(19).setTo(0);
	img(cv::Rect(5, 5, 2, 2)).setTo(0);  // rows 5-6, cols 5-6
	const std::string f =
	    (fs::temp_directory_path() / "gvgmap_world_g.png").string();
	cv::imwrite(f, img);
	TWorldLoadOptions o;
	o.resolution = 0.1;
	const TWorld w = loadWorld(f, o);
	// Free space: x in [0.1, 1.9], y in [0.1, 0.9]: perimeter 5.2 m, plus
	// the block's 0.8 m. Lower-left image corner = (0, 0), y up: the block
	// (rows 5-6 of 10) spans y in [0.3, 0.5], x in [0.5, 0.7].
	EXPECT_NEAR(totalLength(w), 5.2 + 0.8, 1e-9);
	EXPECT_NEAR(w.min_corner.x, 0.1, 1e-9);
	EXPECT_NEAR(w.max_corner.y, 0.9, 1e-9);
	bool block = false;
	for (const auto& s : w.walls)
		if (std::abs(s.a.x - 0.5) < 1e-9 && std::abs(s.b.x - 0.5) < 1e-9)
		{
			block = true;
			EXPECT_NEAR(std::min(s.a.y, s.b.y), 0.3, 1e-9);
			EXPECT_NEAR(std::max(s.a.y, s.b.y), 0.5, 1e-9);
		}
	EXPECT_TRUE(block);
}

TEST(worldLoader, everyShippedWorldLoads)
{
	const fs::path dir = fs::path(GVGMAP_SOURCE_DIR) / "share/gvgmap/worlds";
	size_t n = 0;
	for (const auto& e : fs::directory_iterator(dir))
	{
		if (e.path().extension() != ".yaml")
			continue;
		const TWorld w = loadWorld(e.path().string());
		EXPECT_GE(w.walls.size(), 4u) << e.path();
		EXPECT_GE(w.landmarks.size(), 4u) << e.path();
		EXPECT_TRUE(w.free_point.has_value()) << e.path();
		n++;
	}
	EXPECT_EQ(n, 10u);
}

TEST(worldLoader, rosMapServerYamlAndMrptGridmapUseTheirOrigin)
{
	// 20 x 10 cells at 0.1 m, obstacle border: the free inside is
	// [0.1, 1.9] x [0.1, 0.9] in image coordinates, shifted by the origin.
	cv::Mat img(10, 20, CV_8UC1, cv::Scalar(254));
	img.row(0).setTo(0);
	img.row(9).setTo(0);
	img.col(0).setTo(0);
	img.col(19).setTo(0);
	const fs::path dir = fs::temp_directory_path();
	cv::imwrite((dir / "gvgmap_world_ros.pgm").string(), img);
	const auto yamlFile = tmpFile(
	    "ros.yaml",
	    "image: gvgmap_world_ros.pgm\nresolution: 0.1\norigin: [-5.0, 2.0, "
	    "0.0]\n"
	    "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
	const TWorld ros = loadWorld(yamlFile);
	EXPECT_NEAR(totalLength(ros), 5.2, 1e-6);
	EXPECT_NEAR(ros.min_corner.x, -4.9, 1e-6);
	EXPECT_NEAR(ros.min_corner.y, 2.1, 1e-6);
	EXPECT_NEAR(ros.max_corner.x, -3.1, 1e-6);

	// The same map as an MRPT .gridmap.gz.
	mrpt::maps::COccupancyGridMap2D g(-5.0, -3.0, 2.0, 3.0, 0.1);
	for (int cy = 0; cy < 10; cy++)
		for (int cx = 0; cx < 20; cx++)
			g.setCell(
			    cx, cy,
			    (cx == 0 || cy == 0 || cx == 19 || cy == 9) ? 0.0f : 1.0f);
	const std::string gz = (dir / "gvgmap_world.gridmap.gz").string();
	{
		mrpt::io::CFileGZOutputStream f(gz);
		auto arch = mrpt::serialization::archiveFrom(f);
		arch << g;
	}
	const TWorld grid = loadWorld(gz);
	EXPECT_NEAR(totalLength(grid), 5.2, 1e-6);
	EXPECT_NEAR(grid.min_corner.x, -4.9, 1e-6);
	EXPECT_NEAR(grid.min_corner.y, 2.1, 1e-6);
	EXPECT_NE(
	    errorOf(tmpFile("x.gridmap", "not a grid")).find("not an MRPT"),
	    std::string::npos);
}
