#include <gtest/gtest.h>
#include <gvgmap/topo/render.h>
#include <mrpt/opengl/COpenGLScene.h>
#include <mrpt/opengl/CPointCloud.h>
#include <mrpt/opengl/CSetOfLines.h>
#include <mrpt/opengl/CSphere.h>
#include <mrpt/opengl/CText.h>
#include <mrpt/poses/CPose2D.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <set>

using namespace gvgmap;
using gvgmap::laser::TMeetPointType;
using mrpt::math::TPoint2D;
using mrpt::math::TPose2D;

namespace
{
const std::string kOutDir = std::string(GVGMAP_BINARY_DIR) + "/test-output";

gvg::TMeetPoint makeNode(
    uint32_t id, TMeetPointType type, const TPose2D& mapPose,
    const TPose2D& odoPose, double clearance,
    const std::vector<gvg::TExit>& exits)
{
	gvg::TMeetPoint n;
	n.id = id;
	n.type = type;
	n.mapPose = mapPose;
	n.pose = odoPose;
	n.clearance = clearance;
	n.exits = exits;
	n.degree = static_cast<uint32_t>(exits.size());
	return n;
}

void addWall(
    std::vector<TPoint2D>& pts, const TPoint2D& a, const TPoint2D& b, size_t n)
{
	for (size_t i = 0; i < n; i++)
		pts.push_back(a + (b - a) * (double(i) / double(n - 1)));
}

/** An L corridor: east from a T junction (N0 at the origin, branch to the
 * north unexplored), a left turn at (10, 0) (N1, whose odometry pose has
 * drifted by -0.05 rad), and a dead end at (10, 8) (N2). 1000 wall points,
 * the robot path 0.3 m off the GVG. Nothing within 3 m of (4, 5). */
topo::TMapRenderData makeSmallMap()
{
	topo::TMapRenderData d;
	d.title = "render_unittest: L corridor";
	auto& g = d.graph;
	g.nodes.push_back(makeNode(
	    0, TMeetPointType::TJunctionLeft, {0, 0, 0}, {0, 0, 0}, 1.0,
	    {{0, true, 0}, {M_PI_2, false, -1}, {M_PI, true, -1}}));
	g.nodes.push_back(makeNode(
	    1, TMeetPointType::TurnLeft, {10, 0, M_PI_2},
	    {10.2, -0.1, M_PI_2 - 0.05}, 1.0,
	    {{M_PI - 0.05, true, 0}, {M_PI_2 - 0.05, true, 1}}));
	g.nodes.push_back(makeNode(
	    2, TMeetPointType::DeadEnd, {10, 8, M_PI_2}, {10, 8, M_PI_2}, 0.9,
	    {{-M_PI_2, true, 1}}));

	gvg::TGvgEdge e0;
	e0.id = 0;
	e0.from = 0;
	e0.to = 1;
	for (int k = 1; k <= 9; k++)
		e0.polyline.emplace_back(k, 0);
	e0.length = 10;
	gvg::TGvgEdge e1;
	e1.id = 1;
	e1.from = 1;
	e1.to = 2;
	// In N1's frame (yaw pi/2): local x is the map's +y.
	for (int k = 1; k <= 7; k++)
		e1.polyline.emplace_back(k, 0);
	e1.length = 8;
	g.edges = {e0, e1};

	for (int i = 0; i <= 40; i++)
		d.trajectory.emplace_back(-1 + 10.7 * i / 40.0, 0.3, 0.0);
	for (int i = 1; i <= 30; i++)
		d.trajectory.emplace_back(9.7, 0.3 + 7.7 * i / 30.0, M_PI_2);

	addWall(d.scanPoints, {-2, -1}, {11, -1}, 300);
	addWall(d.scanPoints, {1, 1}, {9, 1}, 200);
	addWall(d.scanPoints, {11, -1}, {11, 9}, 250);
	addWall(d.scanPoints, {9, 1}, {9, 9}, 200);
	addWall(d.scanPoints, {9, 9}, {11, 9}, 50);
	return d;
}

/** A rectangular loop 30 x 14 m with every layer: a revisit edge closing
 * the loop, an unexplored dead-end branch, a drifting ground truth and
 * reference junctions. */
topo::TMapRenderData makeLoopMap()
{
	topo::TMapRenderData d;
	d.title = "render_unittest: loop with every layer";
	auto& g = d.graph;
	const std::vector<TPoint2D> corner = {{0, 0}, {30, 0}, {30, 14}, {0, 14}};
	const std::vector<TMeetPointType> types = {
	    TMeetPointType::TurnLeft, TMeetPointType::TJunctionRight,
	    TMeetPointType::Crossing, TMeetPointType::TurnLeft};
	for (uint32_t i = 0; i < 4; i++)
	{
		const double yaw = i * M_PI_2;
		// leave along the next side, back along the previous one
		std::vector<gvg::TExit> exits = {
		    {yaw, true, int32_t(i)},
		    {yaw + M_PI_2, true, int32_t((i + 3) % 4)}};
		if (types[i] == TMeetPointType::TJunctionRight)
			exits.push_back({yaw + M_PI, false, -1});
		if (types[i] == TMeetPointType::Crossing)
		{
			exits.push_back({yaw - M_PI_2, false, -1});
			exits.push_back({yaw + M_PI, true, 4});
		}
		g.nodes.push_back(makeNode(
		    i, types[i], {corner[i].x, corner[i].y, yaw},
		    {corner[i].x, corner[i].y, yaw}, 1.1, exits));
	}
	g.nodes.push_back(makeNode(
	    4, TMeetPointType::DeadEnd, {36, 14, 0}, {36, 14, 0}, 0.8,
	    {{M_PI, true, 5}}));
	for (uint32_t i = 0; i < 4; i++)
	{
		gvg::TGvgEdge e;
		e.id = i;
		e.from = i;
		e.to = (i + 1) % 4;
		const double L = (i % 2 == 0) ? 30 : 14;
		for (int k = 1; k < int(L); k++)
			e.polyline.emplace_back(k, 0.15 * std::sin(k * 0.7));
		e.revisit = (i == 3);
		g.edges.push_back(e);
	}
	gvg::TGvgEdge spur;
	spur.id = 4;
	spur.from = 2;
	spur.to = 4;
	g.edges.push_back(spur);

	for (int lap = 0; lap < 1; lap++)
		for (int i = 0; i <= 400; i++)
		{
			const double s = 88.0 * i / 400.0;
			TPose2D p;
			if (s < 30)
				p = {s, 0.2, 0};
			else if (s < 44)
				p = {29.8, s - 30, M_PI_2};
			else if (s < 74)
				p = {30 - (s - 44), 13.8, M_PI};
			else
				p = {0.2, 14 - (s - 74), -M_PI_2};
			d.trajectory.push_back(p);
			d.truthTrajectory.emplace_back(
			    p.x + 0.25 * std::sin(s * 0.15), p.y + 0.25 * std::cos(s * 0.1),
			    p.phi);
		}
	const double w = 1.2;
	addWall(d.scanPoints, {-w, -w}, {30 + w, -w}, 3000);
	addWall(d.scanPoints, {30 + w, -w}, {30 + w, 14 + w}, 1500);
	addWall(d.scanPoints, {-w, 14 + w}, {38, 14 + w}, 3000);
	addWall(d.scanPoints, {-w, -w}, {-w, 14 + w}, 1500);
	addWall(d.scanPoints, {w, w}, {30 - w, w}, 2500);
	addWall(d.scanPoints, {30 - w, w}, {30 - w, 14 - w}, 1000);
	addWall(d.scanPoints, {w, 14 - w}, {30 - w, 14 - w}, 2500);
	addWall(d.scanPoints, {w, w}, {w, 14 - w}, 1000);
	addWall(d.scanPoints, {30 + w, 14 - w}, {38, 14 - w}, 700);
	addWall(d.scanPoints, {38, 14 - w}, {38, 14 + w}, 200);
	d.referenceJunctions = {{0.3, -0.2}, {30.4, 0.2}, {29.4, 14.5}, {0, 13.6}};
	return d;
}

cv::Vec3b pixelAt(const cv::Mat& img, const topo::TPngMapping& m, TPoint2D p)
{
	const cv::Point2d q = m.toPixel(p);
	return img.at<cv::Vec3b>(cvRound(q.y), cvRound(q.x));
}

cv::Vec3b bgr(const mrpt::img::TColor& c)
{
	return cv::Vec3b(c.B, c.G, c.R);
}

size_t countSpheres(const mrpt::opengl::COpenGLScene& s)
{
	size_t n = 0;
	for (const auto& o : *s.getViewport("main"))
		if (std::dynamic_pointer_cast<mrpt::opengl::CSphere>(o))
			n++;
	return n;
}
}  // namespace

TEST(render, colorForTypeDistinctAndShared)
{
	std::set<std::tuple<int, int, int>> seen;
	for (int i = 0; i < 12; i++)
	{
		const auto t = static_cast<TMeetPointType>(i);
		const auto c = topo::colorForType(t);
		EXPECT_EQ(c.A, 255);
		const cv::Scalar s = topo::colorForTypeBgr(t);
		EXPECT_EQ(s[0], c.B);
		EXPECT_EQ(s[1], c.G);
		EXPECT_EQ(s[2], c.R);
		seen.insert({c.R, c.G, c.B});
	}
	EXPECT_EQ(seen.size(), 12u);
	EXPECT_EQ(topo::colorForType(TMeetPointType::Crossing).R, 214);
	EXPECT_EQ(topo::colorForType(TMeetPointType::DeadEnd).B, 128);
}

TEST(render, edgePolylineAndExitBearingInMapFrame)
{
	const auto d = makeSmallMap();
	const auto p1 = topo::edgePolylineInMap(d.graph, d.graph.edges[1]);
	ASSERT_EQ(p1.size(), 9u);  // from node + 7 points + to node
	EXPECT_NEAR(p1.front().x, 10, 1e-12);
	EXPECT_NEAR(p1.front().y, 0, 1e-12);
	EXPECT_NEAR(p1[3].x, 10, 1e-12);  // local (3, 0) in a yaw pi/2 frame
	EXPECT_NEAR(p1[3].y, 3, 1e-12);
	EXPECT_NEAR(p1.back().y, 8, 1e-12);

	gvg::TGvgEdge bad;
	bad.from = 0;
	bad.to = 7;
	EXPECT_TRUE(topo::edgePolylineInMap(d.graph, bad).empty());

	// N1's odometry yaw lags its map yaw by 0.05 rad: exits rotate back.
	const auto& n1 = d.graph.nodes[1];
	const double b0 = topo::exitBearingInMap(n1, n1.exits[0]);
	EXPECT_NEAR(std::abs(b0), M_PI, 1e-12);  // west; wrapped to [-pi, pi]
	EXPECT_NEAR(topo::exitBearingInMap(n1, n1.exits[1]), M_PI_2, 1e-12);
	gvg::TMeetPoint drifted = n1;
	drifted.pose.phi = 0.1;
	drifted.mapPose.phi = 0.3;
	EXPECT_NEAR(
	    topo::exitBearingInMap(drifted, gvg::TExit{3.0, false, -1}),
	    3.2 - 2 * M_PI, 1e-12);

	const auto b = topo::computeMapBounds(d);
	EXPECT_FALSE(b.empty);
	EXPECT_NEAR(b.min.x, -2, 1e-12);
	EXPECT_NEAR(b.min.y, -1, 1e-12);
	EXPECT_NEAR(b.max.x, 11, 1e-12);
	EXPECT_NEAR(b.max.y, 9, 1e-12);
}

TEST(render, pngSmallMap)
{
	std::filesystem::create_directories(kOutDir);
	const std::string path = kOutDir + "/render_test.png";
	std::filesystem::remove(path);
	const auto d = makeSmallMap();
	const topo::TPngOptions opts;
	topo::writeMapPng(d, path, opts);
	ASSERT_TRUE(std::filesystem::exists(path));
	EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));

	const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
	ASSERT_FALSE(img.empty());
	const auto m = topo::computePngMapping(d, opts);
	EXPECT_DOUBLE_EQ(m.scale, 20.0);  // 1 / 0.05, no downscaling needed
	EXPECT_EQ(img.cols, m.width);
	EXPECT_EQ(img.rows, m.height);
	EXPECT_LE(img.cols, opts.max_size_px);
	EXPECT_LE(img.rows, opts.max_size_px);
	// 13 x 10 m of bounds at 20 px/m
	EXPECT_EQ(m.mapArea.width, 260);
	EXPECT_EQ(m.mapArea.height, 200);
	EXPECT_GE(m.legendX, m.mapArea.x + m.mapArea.width);

	// x right, y up: N1 (10, 0) right of N0, N2 (10, 8) above N1.
	const cv::Point2d q0 = m.toPixel({0, 0}), q1 = m.toPixel({10, 0}),
	                  q2 = m.toPixel({10, 8});
	EXPECT_NEAR(q1.x - q0.x, 200, 1e-9);
	EXPECT_NEAR(q2.y - q1.y, -160, 1e-9);
	EXPECT_NEAR(m.toMap(q2).x, 10, 1e-9);
	EXPECT_NEAR(m.toMap(q2).y, 8, 1e-9);

	for (const auto& n : d.graph.nodes)
		EXPECT_EQ(
		    pixelAt(img, m, {n.mapPose.x, n.mapPose.y}),
		    bgr(topo::colorForType(n.type)))
		    << "node " << n.id;
	// Edge 1, composed with N1's yaw, runs up x = 10: dark orange there.
	EXPECT_EQ(pixelAt(img, m, {10, 4}), cv::Vec3b(0, 110, 220));
	// Nothing near (4, 5): white background.
	EXPECT_EQ(pixelAt(img, m, {4, 5}), cv::Vec3b(255, 255, 255));
	// A wall point: light grey.
	EXPECT_EQ(pixelAt(img, m, {11, 4}), cv::Vec3b(175, 175, 175));
}

TEST(render, pngLargeMapIsDownscaled)
{
	topo::TMapRenderData d;
	for (int i = 0; i <= 200; i++)
		d.trajectory.emplace_back(i, 0, 0);
	for (int i = 0; i <= 2000; i++)
	{
		d.scanPoints.emplace_back(0.1 * i, -1.5);
		d.scanPoints.emplace_back(0.1 * i, 1.5);
	}
	d.graph.nodes.push_back(makeNode(
	    0, TMeetPointType::DeadEnd, {0, 0, 0}, {0, 0, 0}, 1.5, {{0, true, 0}}));
	d.graph.nodes.push_back(makeNode(
	    1, TMeetPointType::OpenSpace, {200, 0, 0}, {200, 0, 0}, 1.5,
	    {{M_PI, true, 0}, {0, false, -1}}));
	gvg::TGvgEdge e;
	e.from = 0;
	e.to = 1;
	d.graph.edges.push_back(e);

	topo::TPngOptions opts;
	opts.draw_labels = false;  // labels reserve extra room on the right
	const auto m = topo::computePngMapping(d, opts);
	// bounds x in [-1.5, 201.5]: 203 m in 2400 - 2*40 - 240 = 2080 px
	EXPECT_NEAR(m.scale, 2080.0 / 203.0, 1e-9);
	EXPECT_LT(m.scale, 1.0 / opts.resolution);
	EXPECT_EQ(m.mapArea.width, 2080);
	EXPECT_LE(m.width, opts.max_size_px);
	EXPECT_LE(m.height, opts.max_size_px);

	std::filesystem::create_directories(kOutDir);
	// With labels: N1's label spills right of the map, the map shrinks.
	const topo::TPngOptions defaults;
	const auto ml = topo::computePngMapping(d, defaults);
	EXPECT_LT(ml.scale, m.scale);
	EXPECT_LE(ml.width, defaults.max_size_px);
	EXPECT_GE(
	    ml.legendX - (ml.mapArea.x + ml.mapArea.width), defaults.margin_px);

	const std::string path = kOutDir + "/render_large_test.png";
	topo::writeMapPng(d, path, defaults);
	const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
	ASSERT_FALSE(img.empty());
	EXPECT_EQ(img.cols, ml.width);
	EXPECT_EQ(img.rows, ml.height);
	EXPECT_LE(img.cols, defaults.max_size_px);
	EXPECT_LE(img.rows, defaults.max_size_px);
	EXPECT_EQ(
	    pixelAt(img, ml, {200, 0}),
	    bgr(topo::colorForType(TMeetPointType::OpenSpace)));

	// A smaller budget shrinks it further; still within the limit.
	topo::TPngOptions small;
	small.max_size_px = 800;
	small.draw_labels = false;
	const cv::Mat img2 = topo::renderMapImage(d, small);
	EXPECT_LE(img2.cols, 800);
	EXPECT_LE(img2.rows, 800);
	EXPECT_NEAR(
	    topo::computePngMapping(d, small).scale, (800 - 80 - 240) / 203.0,
	    1e-9);
}

TEST(render, pngLoopMapAndEmptyMap)
{
	std::filesystem::create_directories(kOutDir);
	const auto d = makeLoopMap();
	const std::string path = kOutDir + "/render_loop_test.png";
	topo::writeMapPng(d, path);
	const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
	ASSERT_FALSE(img.empty());
	const auto m = topo::computePngMapping(d);
	EXPECT_EQ(
	    pixelAt(img, m, {30, 14}),
	    bgr(topo::colorForType(TMeetPointType::Crossing)));

	// No data at all still gives a valid (blank) picture.
	const std::string emptyPath = kOutDir + "/render_empty_test.png";
	topo::writeMapPng(topo::TMapRenderData(), emptyPath);
	const cv::Mat e = cv::imread(emptyPath, cv::IMREAD_COLOR);
	ASSERT_FALSE(e.empty());
	const auto me = topo::computePngMapping(topo::TMapRenderData());
	EXPECT_EQ(pixelAt(e, me, {0, 0}), cv::Vec3b(255, 255, 255));
}

// Reference edges (e.g. a true GVG) widen the bounds and are drawn in black
// where no GVG edge covers them.
TEST(render, referenceEdges)
{
	auto d = makeSmallMap();
	d.referenceEdges = {{{0, -3}, {14, -3}}, {{14, -3}, {14, 9}}};
	const auto b = topo::computeMapBounds(d);
	EXPECT_NEAR(b.min.y, -3, 1e-12);
	EXPECT_NEAR(b.max.x, 14, 1e-12);
	topo::TPngOptions o;
	o.draw_labels = false;
	const cv::Mat img = topo::renderMapImage(d, o);
	const auto m = topo::computePngMapping(d, o);
	for (const TPoint2D p : {TPoint2D(7, -3), TPoint2D(14, 4)})
	{
		const cv::Vec3b c = pixelAt(img, m, p);  // anti-aliased: near black
		EXPECT_LT(c[0] + c[1] + c[2], 120) << p.asString();
	}
	const auto lines = std::dynamic_pointer_cast<mrpt::opengl::CSetOfLines>(
	    topo::buildMap3DScene(d)->getByName("reference_edges"));
	ASSERT_TRUE(lines);
	EXPECT_EQ(lines->size(), 2u);
}

// An open space anchored on node 1 (whose map pose differs from its
// odometry pose): filled where it is, cut out at its hole, outlined in 3D.
TEST(render, openSpaceFilledWithItsHole)
{
	auto d = makeSmallMap();
	const mrpt::poses::CPose2D anchor(d.graph.nodes[1].mapPose);
	const auto local = [&](std::vector<TPoint2D> mapPoly)
	{
		for (auto& p : mapPoly)
		{
			TPoint2D q;
			anchor.inverseComposePoint(p.x, p.y, q.x, q.y);
			p = q;
		}
		return mapPoly;
	};
	gvg::TOpenSpace os;
	os.anchor = 1;
	os.nodes = {1};
	os.outline = local({{11, 1}, {13, 1}, {13, 6}, {11, 6}});
	os.holes = {local({{11.6, 3.6}, {11.6, 4.4}, {12.4, 4.4}, {12.4, 3.6}})};
	os.area = 10 - 0.64;
	d.graph.openSpaces = {os};
	d.graph.nodes[1].openSpace = 0;
	topo::TPngOptions o;
	o.draw_labels = false;
	const cv::Mat img = topo::renderMapImage(d, o);
	const auto m = topo::computePngMapping(d, o);
	const cv::Vec3b in = pixelAt(img, m, {12.5, 2});  // BGR
	EXPECT_LT(in[0], 200);  // yellow tint: blue down, red and green up
	EXPECT_GT(in[1], 230);
	EXPECT_GT(in[2], 245);
	EXPECT_EQ(pixelAt(img, m, {12, 4}), cv::Vec3b(255, 255, 255));  // hole
	EXPECT_EQ(pixelAt(img, m, {14.5, 3}), cv::Vec3b(255, 255, 255));
	const auto lines = std::dynamic_pointer_cast<mrpt::opengl::CSetOfLines>(
	    topo::buildMap3DScene(d)->getByName("open_spaces"));
	ASSERT_TRUE(lines);
	EXPECT_EQ(lines->size(), 8u);  // outline and hole, 4 sides each
	double x0, y0, z0, x1, y1, z1;
	lines->getLineByIndex(0, x0, y0, z0, x1, y1, z1);
	EXPECT_NEAR(x0, 11, 1e-9);
	EXPECT_NEAR(y0, 1, 1e-9);
}

TEST(render, pngToMissingDirectoryThrows)
{
	const auto d = makeSmallMap();
	EXPECT_ANY_THROW(
	    topo::writeMapPng(d, kOutDir + "/no/such/dir/render_test.png"));
}

TEST(render, scene3DRoundTrip)
{
	std::filesystem::create_directories(kOutDir);
	const std::string path = kOutDir + "/render_test.3Dscene";
	std::filesystem::remove(path);
	const auto d = makeSmallMap();
	topo::writeMap3DScene(d, path);
	ASSERT_TRUE(std::filesystem::exists(path));
	EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));

	mrpt::opengl::COpenGLScene scene;
	ASSERT_TRUE(scene.loadFromFile(path));
	EXPECT_TRUE(scene.followCamera());
	EXPECT_EQ(countSpheres(scene), 3u);
	for (const auto& n : d.graph.nodes)
	{
		const auto o = scene.getByName("N" + std::to_string(n.id));
		ASSERT_TRUE(o) << "node " << n.id;
		const auto sph = std::dynamic_pointer_cast<mrpt::opengl::CSphere>(o);
		ASSERT_TRUE(sph);
		EXPECT_NEAR(sph->getRadius(), 0.15, 1e-6);
		EXPECT_NEAR(sph->getPoseX(), n.mapPose.x, 1e-5);  // float on disk
		EXPECT_NEAR(sph->getPoseY(), n.mapPose.y, 1e-5);
		EXPECT_NEAR(sph->getPoseZ(), 0.3, 1e-5);
		EXPECT_EQ(sph->getColor_u8(), topo::colorForType(n.type));
		const auto label = std::dynamic_pointer_cast<mrpt::opengl::CText>(
		    scene.getByName("N" + std::to_string(n.id) + "_label"));
		ASSERT_TRUE(label);
		EXPECT_EQ(
		    label->getString(), "N" + std::to_string(n.id) + " " +
		                            laser::toString(n.type) + " d" +
		                            std::to_string(n.degree));
	}

	const auto pc = scene.getByClass<mrpt::opengl::CPointCloud>();
	ASSERT_TRUE(pc);
	EXPECT_EQ(pc->size(), 1000u);
	EXPECT_NEAR((*pc)[0].x, -2.0, 1e-6);
	EXPECT_NEAR((*pc)[0].y, -1.0, 1e-6);

	const auto edges = std::dynamic_pointer_cast<mrpt::opengl::CSetOfLines>(
	    scene.getByName("gvg_edges"));
	ASSERT_TRUE(edges);
	// (1 + 9 + 1) - 1 segments for edge 0, (1 + 7 + 1) - 1 for edge 1
	EXPECT_EQ(edges->size(), 10u + 8u);
	EXPECT_NEAR(edges->getLineWidth(), 3.0, 1e-6);
	const auto traj = std::dynamic_pointer_cast<mrpt::opengl::CSetOfLines>(
	    scene.getByName("trajectory"));
	ASSERT_TRUE(traj);
	EXPECT_EQ(traj->size(), d.trajectory.size() - 1);
	const auto unexplored =
	    std::dynamic_pointer_cast<mrpt::opengl::CSetOfLines>(
	        scene.getByName("exits_unexplored"));
	ASSERT_TRUE(unexplored);
	EXPECT_EQ(unexplored->size(), d.graph.countUnexploredExits());

	// The loop map, for a look in SceneViewer3D.
	topo::writeMap3DScene(makeLoopMap(), kOutDir + "/render_loop_test.3Dscene");
}
