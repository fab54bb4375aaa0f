/* repairScan(): ranges a corrupt file can hold are made invalid before MRPT
 * sees them, and impossible headers are refused. */
#include <gtest/gtest.h>
#include <gvgmap/laser/scanRepair.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/poses/CPose3D.h>

#include <cmath>
#include <limits>

using gvgmap::laser::repairScan;
using mrpt::obs::CObservation2DRangeScan;

namespace
{
CObservation2DRangeScan scanOf(const std::vector<float>& ranges)
{
	CObservation2DRangeScan s;
	s.aperture = M_PI;
	s.maxRange = 80;
	s.resizeScan(ranges.size());
	for (size_t i = 0; i < ranges.size(); i++)
	{
		s.setScanRange(i, ranges[i]);
		s.setScanRangeValidity(i, true);
	}
	return s;
}
}  // namespace

TEST(scanRepair, corruptRangesBecomeInvalidNoEchoes)
{
	const float inf = std::numeric_limits<float>::infinity();
	const float nan = std::numeric_limits<float>::quiet_NaN();
	// Ranges of a flipped-byte SENA scan (1e30, -4e20) among good ones;
	// 81.9 is SENA's own "no echo" (maxRange 80), 89 just within the slack.
	auto s =
	    scanOf({2.5f, 1e30f, -4.6e20f, nan, inf, 81.9f, 89.f, 0.f, 90.f, -1.f});
	s.setScanRangeValidity(9, false);  // flagged invalid, still impossible
	const auto r = repairScan(s);
	EXPECT_TRUE(r.unusable.empty());
	EXPECT_EQ(r.impossibleRanges, 3u);  // 1e30, -4.6e20 and 90 (9 invalid)
	const std::vector<bool> valid = {true, false, false, false, false,
	                                 true, true,  true,  false, false};
	const std::vector<float> range = {2.5f,  80, 80, 80, 80,
	                                  81.9f, 89, 0,  80, 80};
	for (size_t i = 0; i < valid.size(); i++)
	{
		EXPECT_EQ(s.getScanRangeValidity(i), valid[i]) << i;
		EXPECT_EQ(s.getScanRange(i), range[i]) << i;
	}
}

TEST(scanRepair, repairedScanInsertsIntoAnMrptGrid)
{
	// Unrepaired, MRPT 2.5.8 aborts in resizeGrid on this scan.
	auto s = scanOf(std::vector<float>(181, 3.f));
	s.setScanRange(40, 1e36f);
	s.setScanRange(41, -9.7e32f);
	ASSERT_EQ(repairScan(s).impossibleRanges, 2u);
	mrpt::maps::COccupancyGridMap2D grid(-10, 10, -10, 10, 0.1f);
	grid.insertObservation(s, mrpt::poses::CPose3D());
	EXPECT_LE(grid.getXMax() - grid.getXMin(), 200.f);
	EXPECT_LE(grid.getYMax() - grid.getYMin(), 200.f);
}

TEST(scanRepair, impossibleHeadersAreRefused)
{
	const auto problem = [](auto edit)
	{
		auto s = scanOf({1.f, 2.f});
		edit(s);
		const auto before = s.getScanRange(0);
		const auto r = repairScan(s);
		EXPECT_EQ(s.getScanRange(0), before) << "an unusable scan is left";
		return r.unusable;
	};
	EXPECT_EQ(problem([](auto&) {}), "");
	EXPECT_EQ(
	    problem([](auto& s) { s.maxRange = std::nanf(""); }),
	    "impossible maxRange nan m");
	EXPECT_EQ(
	    problem([](auto& s) { s.maxRange = 1e6f; }),
	    "impossible maxRange 1e+06 m");
	EXPECT_EQ(
	    problem([](auto& s) { s.aperture = -1.f; }),
	    "impossible aperture -1 rad");
	EXPECT_EQ(
	    problem([](auto& s) { s.aperture = 7.f; }),
	    "impossible aperture 7 rad");
	EXPECT_EQ(
	    problem([](auto& s)
	            { s.sensorPose = mrpt::poses::CPose3D(1e9, 0, 0, 0, 0, 0); }),
	    "sensorPose (1e+09, 0, 0) m from the robot");
	EXPECT_EQ(
	    problem(
	        [](auto& s) {
		        s.sensorPose =
		            mrpt::poses::CPose3D(0, 0, 0, std::nan(""), 0, 0);
	        }),
	    "sensorPose not finite");
}
