/* gvgmap topo tests: a small fully populated GVG and field-wise equality. */
#pragma once

#include <gtest/gtest.h>
#include <gvgmap/gvg/TGvgGraph.h>

#include <unistd.h>
#include <cstdint>
#include <filesystem>
#include <string>

namespace gvgmap::topo::test
{
inline mrpt::poses::CPosePDFGaussian gaussian(
    double x, double y, double phi, double base)
{
	mrpt::math::CMatrixDouble33 c;
	for (int r = 0; r < 3; r++)
		for (int k = 0; k < 3; k++)
			c(r, k) = (r == k) ? base * (r + 1) : base * 0.1 * (r + k + 1);
	return {mrpt::poses::CPose2D(x, y, phi), c};
}

/** Three meet-points 0 -> 1 -> 2 plus a revisit edge 2 -> 0; every field of
 * TGvgGraph holds a distinct non-default value. */
inline gvg::TGvgGraph makeGraph()
{
	gvg::TGvgGraph g;
	const laser::TMeetPointType types[3] = {
	    laser::TMeetPointType::Crossing, laser::TMeetPointType::TJunctionLeft,
	    laser::TMeetPointType::DeadEnd};
	for (uint32_t i = 0; i < 3; i++)
	{
		gvg::TMeetPoint n;
		n.id = i;
		n.type = types[i];
		n.degree = 4 - i;
		n.pose = {1.0 + i, -2.5 * i, 0.1 * i};
		n.mapPose = {1.25 + i, -2.5 * i + 0.125, 0.1 * i - 0.5};
		n.clearance = 0.75 + 0.5 * i;
		for (uint32_t k = 0; k < n.degree; k++)
			n.exits.push_back(
			    {-1.5 + 0.75 * k, k % 2 == 0, k == 0 ? int32_t(i) : -1});
		n.observations = 10 + i;
		n.visits = 1 + (i == 0);
		n.firstSeen = 100.5 + 7 * i;
		n.hasTruth = (i != 1);
		if (n.hasTruth)
			n.truthPose = {1.0625 + i, -2.5 * i - 0.0625, 0.2};
		g.nodes.push_back(n);
	}
	const uint32_t ends[3][2] = {{0, 1}, {1, 2}, {2, 0}};
	for (uint32_t i = 0; i < 3; i++)
	{
		gvg::TGvgEdge e;
		e.id = i;
		e.from = ends[i][0];
		e.to = ends[i][1];
		e.length = 3.5 + i;
		e.widthProfile = {1.5, 1.75 + i, 2.0};
		e.polyline = {{0, 0}, {1.5, 0.25 * i}, {3.0 + i, -0.5}};
		e.relPose = gaussian(3.0 + i, 0.5 - i, 0.3 * (i + 1), 0.01 * (i + 1));
		e.revisit = (i == 2);
		g.edges.push_back(e);
	}
	return g;
}

inline void expectPoseEq(
    const mrpt::math::TPose2D& a, const mrpt::math::TPose2D& b,
    const std::string& what)
{
	EXPECT_DOUBLE_EQ(a.x, b.x) << what;
	EXPECT_DOUBLE_EQ(a.y, b.y) << what;
	EXPECT_DOUBLE_EQ(a.phi, b.phi) << what;
}

inline void expectGraphEq(const gvg::TGvgGraph& a, const gvg::TGvgGraph& b)
{
	ASSERT_EQ(a.nodes.size(), b.nodes.size());
	ASSERT_EQ(a.edges.size(), b.edges.size());
	for (size_t i = 0; i < a.nodes.size(); i++)
	{
		const auto &x = a.nodes[i], &y = b.nodes[i];
		const std::string w = "node " + std::to_string(i);
		EXPECT_EQ(x.id, y.id) << w;
		EXPECT_EQ(x.type, y.type) << w;
		EXPECT_EQ(x.degree, y.degree) << w;
		expectPoseEq(x.pose, y.pose, w + " pose");
		expectPoseEq(x.mapPose, y.mapPose, w + " mapPose");
		EXPECT_EQ(x.clearance, y.clearance) << w;
		ASSERT_EQ(x.exits.size(), y.exits.size()) << w;
		for (size_t k = 0; k < x.exits.size(); k++)
		{
			EXPECT_EQ(x.exits[k].bearing, y.exits[k].bearing) << w;
			EXPECT_EQ(x.exits[k].explored, y.exits[k].explored) << w;
			EXPECT_EQ(x.exits[k].edge, y.exits[k].edge) << w;
		}
		EXPECT_EQ(x.observations, y.observations) << w;
		EXPECT_EQ(x.visits, y.visits) << w;
		EXPECT_EQ(x.firstSeen, y.firstSeen) << w;
		expectPoseEq(x.truthPose, y.truthPose, w + " truth");
		EXPECT_EQ(x.hasTruth, y.hasTruth) << w;
	}
	for (size_t i = 0; i < a.edges.size(); i++)
	{
		const auto &x = a.edges[i], &y = b.edges[i];
		const std::string w = "edge " + std::to_string(i);
		EXPECT_EQ(x.id, y.id) << w;
		EXPECT_EQ(x.from, y.from) << w;
		EXPECT_EQ(x.to, y.to) << w;
		EXPECT_EQ(x.length, y.length) << w;
		EXPECT_EQ(x.widthProfile, y.widthProfile) << w;
		ASSERT_EQ(x.polyline.size(), y.polyline.size()) << w;
		for (size_t k = 0; k < x.polyline.size(); k++)
			EXPECT_EQ(x.polyline[k], y.polyline[k]) << w;
		expectPoseEq(
		    x.relPose.mean.asTPose(), y.relPose.mean.asTPose(), w + " rel");
		EXPECT_EQ(x.relPose.cov, y.relPose.cov) << w;
		EXPECT_EQ(x.revisit, y.revisit) << w;
	}
}

/** A fresh directory per test (ctest runs tests as parallel processes). */
class TempDirTest : public ::testing::Test
{
protected:
	void SetUp() override
	{
		const auto* info =
		    ::testing::UnitTest::GetInstance()->current_test_info();
		m_dir = std::filesystem::temp_directory_path() /
		        ("gvgmap_topo_" + std::string(info->name()) + "_" +
		         std::to_string(::getpid()));
		std::filesystem::remove_all(m_dir);
		std::filesystem::create_directories(m_dir);
	}
	void TearDown() override { std::filesystem::remove_all(m_dir); }
	std::string path(const std::string& name) const
	{
		return (m_dir / name).string();
	}
	std::filesystem::path m_dir;
};

}  // namespace gvgmap::topo::test
