#include <gtest/gtest.h>
#include <gvgmap/obs/CCarmenLogReader.h>
#include <mrpt/core/Clock.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationOdometry.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <vector>

#include "unittest_helpers.h"

using gvgmap::obs::CCarmenLogReader;
using gvgmap::obs::TInputItem;
using mrpt::obs::CObservation2DRangeScan;
using mrpt::obs::CObservationOdometry;

namespace
{
void writeText(const std::string& file, const std::string& text)
{
	std::ofstream f(file, std::ios::binary);
	f << text;
}

std::vector<TInputItem> readAll(CCarmenLogReader& r)
{
	std::vector<TInputItem> items;
	TInputItem it;
	while (r.next(it))
		items.push_back(it);
	return items;
}

bool contains(const std::string& s, const std::string& what)
{
	return s.find(what) != std::string::npos;
}

const char* kSynthetic =
    "# message formats defined: PARAM SYNC ODOM FLASER RLASER TRUEPOS\n"
    "PARAM robot_frontlaser_offset 0.0 nohost 0\n"
    "ODOM 1.5 -2.25 0.5 0.3 -0.1 0 10.25 host 10.25\n"
    "FLASER 5 1.0 2.5 81.9 0 3.25 1.5 -2.25 0.5 1.25 -2.5 0.75 10.5 host "
    "10.5\n"
    "FLASER 5 1.0 2.5 81.9 3.25 1.5 -2.25\n"
    "NEFF 15\n"
    "\n"
    "ODOM 1.75 -2.0 0.625 0.3 -0.1 0 11.0 host 11.0\n";
}  // namespace

TEST(CCarmenLogReader, syntheticLogWithOneMalformedLine)
{
	gvgmap::obs::test::TempDir dir("carmen1");
	const std::string file = dir.file("synthetic.log");
	writeText(file, kSynthetic);

	CCarmenLogReader r(file);
	EXPECT_EQ(r.formatName(), "carmen");
	const auto items = readAll(r);
	ASSERT_EQ(items.size(), 3u);
	EXPECT_EQ(r.itemsRead(), 3u);
	EXPECT_EQ(r.scansRead(), 1u);
	EXPECT_EQ(r.odometryRead(), 2u);
	EXPECT_EQ(r.linesRead(), 8u);
	EXPECT_EQ(r.linesSkipped(), 2u);  // PARAM, NEFF
	EXPECT_FALSE(r.partial());

	// The FLASER line 5 stops after 8 fields where 14 to 16 were expected:
	ASSERT_EQ(r.warnings().size(), 1u);
	EXPECT_EQ(r.warningCount(), 1u);
	const std::string& w = r.warnings()[0];
	EXPECT_EQ(w, file + ":5: FLASER: expected at least 14 fields, got 8");

	// ODOM at line 3:
	const auto odo =
	    std::dynamic_pointer_cast<CObservationOdometry>(items[0].obs);
	ASSERT_TRUE(odo);
	EXPECT_EQ(items[0].lineNumber, 3u);
	EXPECT_EQ(odo->sensorLabel, "ODOM");
	EXPECT_EQ(odo->odometry.x(), 1.5);
	EXPECT_EQ(odo->odometry.y(), -2.25);
	EXPECT_EQ(odo->odometry.phi(), 0.5);
	EXPECT_TRUE(odo->hasVelocities);
	EXPECT_EQ(odo->velocityLocal.vx, 0.3);
	EXPECT_EQ(odo->velocityLocal.omega, -0.1);
	EXPECT_EQ(odo->timestamp, mrpt::Clock::fromDouble(10.25));
	EXPECT_TRUE(items[0].hasOdometry);
	EXPECT_FALSE(items[0].hasTruth);

	// FLASER at line 4:
	const auto& it = items[1];
	const auto scan =
	    std::dynamic_pointer_cast<CObservation2DRangeScan>(it.obs);
	ASSERT_TRUE(scan);
	EXPECT_EQ(it.lineNumber, 4u);
	EXPECT_EQ(scan->sensorLabel, "FLASER");
	ASSERT_EQ(scan->getScanSize(), 5u);
	EXPECT_FLOAT_EQ(scan->getScanRange(0), 1.0f);
	EXPECT_FLOAT_EQ(scan->getScanRange(1), 2.5f);
	EXPECT_FLOAT_EQ(scan->getScanRange(4), 3.25f);
	EXPECT_TRUE(scan->getScanRangeValidity(0));
	EXPECT_TRUE(scan->getScanRangeValidity(1));
	EXPECT_FALSE(scan->getScanRangeValidity(2));  // max range
	EXPECT_FALSE(scan->getScanRangeValidity(3));  // zero
	EXPECT_FLOAT_EQ(scan->getScanRange(2), 81.9f);
	EXPECT_FLOAT_EQ(scan->getScanRange(3), 0.0f);
	EXPECT_TRUE(scan->getScanRangeValidity(4));
	EXPECT_FLOAT_EQ(scan->aperture, static_cast<float>(M_PI));
	EXPECT_TRUE(scan->rightToLeft);
	EXPECT_FLOAT_EQ(scan->maxRange, 81.9f);
	EXPECT_EQ(scan->sensorPose, mrpt::poses::CPose3D());
	EXPECT_EQ(scan->timestamp, mrpt::Clock::fromDouble(10.5));
	EXPECT_TRUE(it.hasTruth);
	EXPECT_EQ(it.truth, mrpt::math::TPose2D(1.5, -2.25, 0.5));
	EXPECT_TRUE(it.hasOdometry);
	EXPECT_EQ(it.odometry, mrpt::math::TPose2D(1.25, -2.5, 0.75));
	EXPECT_FALSE(it.hasOdometryIncrement);
	EXPECT_FALSE(it.sensoryFrame);

	EXPECT_EQ(items[2].lineNumber, 8u);
}

TEST(CCarmenLogReader, nonNumericFieldAndBackwardsTimestamp)
{
	gvgmap::obs::test::TempDir dir("carmen2");
	const std::string file = dir.file("bad.log");
	writeText(
	    file,
	    "ODOM 1 2 0.5 0 0 0 5.0 h 5.0\n"
	    "ODOM 1 2x 0.5 0 0 0 5.5 h 5.5\n"
	    "ODOM 1 2 0.5 0 0 0 4.0 h 4.0\n"
	    "FLASER 2 1 1 0 0 0 0 0 0 3.0 h 3.0\n");
	CCarmenLogReader r(file);
	const auto items = readAll(r);
	// The bad line is skipped, the backwards ODOM is kept, the FLASER at
	// 3.0 s is the first of its own stream:
	ASSERT_EQ(items.size(), 3u);
	ASSERT_EQ(r.warnings().size(), 2u);
	EXPECT_EQ(r.warnings()[0], file + ":2: ODOM: field 3 '2x' is not a number");
	EXPECT_EQ(
	    r.warnings()[1],
	    file +
	        ":3: ODOM timestamp 4.000000 goes backwards (previous "
	        "5.000000)");
	EXPECT_EQ(items[1].lineNumber, 3u);
	EXPECT_EQ(items[1].obs->timestamp, mrpt::Clock::fromDouble(4.0));
}

TEST(CCarmenLogReader, maxRangeOption)
{
	gvgmap::obs::test::TempDir dir("carmen3");
	const std::string file = dir.file("range.log");
	writeText(file, "RLASER 3 7.9 8.0 8.1 0 0 0 0 0 0 1.0 h 1.0\n");
	CCarmenLogReader::TOptions opt;
	opt.maxRange = 8.0;
	CCarmenLogReader r(file, opt);
	TInputItem it;
	ASSERT_TRUE(r.next(it));
	const auto scan =
	    std::dynamic_pointer_cast<CObservation2DRangeScan>(it.obs);
	ASSERT_TRUE(scan);
	EXPECT_EQ(scan->sensorLabel, "RLASER");
	EXPECT_FLOAT_EQ(scan->maxRange, 8.0f);
	EXPECT_TRUE(scan->getScanRangeValidity(0));
	EXPECT_FALSE(scan->getScanRangeValidity(1));
	EXPECT_FALSE(scan->getScanRangeValidity(2));
	EXPECT_FALSE(r.next(it));
	EXPECT_TRUE(r.warnings().empty());
}

TEST(CCarmenLogReader, robotLaser1)
{
	gvgmap::obs::test::TempDir dir("carmen4");
	const std::string file = dir.file("robotlaser.log");
	// 3 beams from -0.5 rad every 0.25 rad (a 0.5 rad field of view
	// starting at -0.5: centred on -0.25), max range 30, 2 remissions,
	// laser 0.2 m ahead of the robot at (1, 2, pi/2).
	writeText(
	    file,
	    "ROBOTLASER1 0 -0.5 0.5 0.25 30.0 0.01 0 3 1.5 30.0 2.5 2 0.1 0.2 "
	    "1 2.2 1.5707963267948966 1 2 1.5707963267948966 0.1 0.2 0.3 0.4 0.5 "
	    "7.5 host 7.5\n");
	CCarmenLogReader r(file);
	TInputItem it;
	ASSERT_TRUE(r.next(it)) << (r.warnings().empty() ? "" : r.warnings()[0]);
	const auto scan =
	    std::dynamic_pointer_cast<CObservation2DRangeScan>(it.obs);
	ASSERT_TRUE(scan);
	EXPECT_EQ(scan->sensorLabel, "ROBOTLASER1");
	ASSERT_EQ(scan->getScanSize(), 3u);
	EXPECT_FLOAT_EQ(scan->getScanRange(2), 2.5f);
	EXPECT_FALSE(scan->getScanRangeValidity(1));
	EXPECT_FLOAT_EQ(scan->maxRange, 30.0f);
	EXPECT_FLOAT_EQ(scan->aperture, 0.5f);
	EXPECT_NEAR(scan->sensorPose.x(), 0.2, 1e-9);
	EXPECT_NEAR(scan->sensorPose.y(), 0.0, 1e-9);
	EXPECT_NEAR(scan->sensorPose.yaw(), -0.25, 1e-9);
	EXPECT_TRUE(it.hasTruth);
	EXPECT_NEAR(it.truth.x, 1.0, 1e-12);
	EXPECT_NEAR(it.truth.y, 2.0, 1e-12);
	EXPECT_EQ(scan->timestamp, mrpt::Clock::fromDouble(7.5));
	EXPECT_EQ(r.scansRead(), 1u);
}

TEST(CCarmenLogReader, gzippedAndTruncatedGzip)
{
	gvgmap::obs::test::TempDir dir("carmen5");
	const std::string file = dir.file("odom.log.gz");
	{
		mrpt::io::CFileGZOutputStream f(file);
		for (int i = 0; i < 20000; i++)
		{
			const std::string l = "ODOM " + std::to_string(i * 0.01) +
			                      " 0.5 0.25 0.1 0 0 " +
			                      std::to_string(i * 0.1) + " host " +
			                      std::to_string(i * 0.1) + "\n";
			f.Write(l.data(), l.size());
		}
	}
	{
		CCarmenLogReader r(file);
		TInputItem it;
		size_t n = 0;
		while (r.next(it))
			n++;
		EXPECT_EQ(n, 20000u);
		EXPECT_FALSE(r.partial());
		EXPECT_TRUE(r.warnings().empty());
	}
	// Keep the first half of the compressed bytes:
	const std::string cut = dir.file("cut.log.gz");
	{
		std::ifstream in(file, std::ios::binary);
		std::vector<char> bytes(
		    (std::istreambuf_iterator<char>(in)),
		    std::istreambuf_iterator<char>());
		std::ofstream out(cut, std::ios::binary);
		out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
	}
	CCarmenLogReader r(cut);
	TInputItem it;
	size_t n = 0;
	while (r.next(it))
		n++;
	EXPECT_TRUE(r.partial());
	EXPECT_GT(n, 1000u);
	EXPECT_LT(n, 20000u);
	EXPECT_EQ(r.error().find('\n'), std::string::npos);
	EXPECT_EQ(r.error().rfind(cut + ":", 0), 0u) << r.error();
	EXPECT_TRUE(contains(r.error(), "truncated")) << r.error();
	EXPECT_FALSE(r.next(it));
}

TEST(CCarmenLogReader, missingFileThrows)
{
	const std::string file = "/nonexistent/dir/no-such-log.log";
	try
	{
		CCarmenLogReader r(file);
		FAIL() << "no exception";
	}
	catch (const std::runtime_error& e)
	{
		EXPECT_EQ(std::string(e.what()).rfind(file + ": cannot open", 0), 0u)
		    << e.what();
	}
}

TEST(CCarmenLogReader, intelCorrected)
{
	const std::string file =
	    gvgmap::obs::test::sharedFile("datasets/carmen/intel-corrected.log.gz");
	if (!std::filesystem::exists(file))
		GTEST_SKIP() << file << " not found: real-data test skipped";

	CCarmenLogReader r(file);
	TInputItem it;
	CObservation2DRangeScan::Ptr first;
	size_t firstLine = 0, firstOdomLine = 0, truthItems = 0;
	mrpt::math::TPose2D firstTruth;
	while (r.next(it))
	{
		auto s = std::dynamic_pointer_cast<CObservation2DRangeScan>(it.obs);
		if (s && !first)
		{
			first = s;
			firstLine = it.lineNumber;
			firstTruth = it.truth;
		}
		if (!s && firstOdomLine == 0)
			firstOdomLine = it.lineNumber;
		if (it.hasTruth)
			truthItems++;
	}
	EXPECT_FALSE(r.partial()) << r.error();
	EXPECT_EQ(r.scansRead(), 910u);
	EXPECT_EQ(r.odometryRead(), 14541u);
	EXPECT_EQ(r.itemsRead(), 910u + 14541u);
	EXPECT_EQ(truthItems, 910u);
	EXPECT_EQ(r.linesRead(), 16365u);
	EXPECT_EQ(r.linesSkipped(), 912u);  // 2 PARAM + 910 NEFF
	// No malformed line, but time goes backwards 1498 times in the ODOM
	// stream (841 ODOM lines have a zero timestamp) and 4 times in FLASER:
	size_t odomBack = 0, laserBack = 0;
	for (const auto& w : r.warnings())
	{
		if (contains(w, ": ODOM timestamp "))
			odomBack++;
		if (contains(w, ": FLASER timestamp "))
			laserBack++;
	}
	EXPECT_EQ(r.warningCount(), 1502u);
	EXPECT_EQ(odomBack, 1498u);
	EXPECT_EQ(laserBack, 4u);
	EXPECT_TRUE(contains(
	    r.warnings()[0],
	    file + ":32: ODOM timestamp 4.885030 goes backwards (previous "
	           "4.890900)"))
	    << r.warnings()[0];
	EXPECT_EQ(firstOdomLine, 5u);

	ASSERT_TRUE(first);
	EXPECT_EQ(firstLine, 175u);
	EXPECT_EQ(first->getScanSize(), 180u);
	EXPECT_FLOAT_EQ(first->getScanRange(0), 1.09f);
	EXPECT_FLOAT_EQ(first->getScanRange(1), 1.08f);
	EXPECT_FLOAT_EQ(first->getScanRange(90), 2.63f);
	EXPECT_EQ(first->timestamp, mrpt::Clock::fromDouble(32.9068));
	EXPECT_NEAR(firstTruth.x, 0.600266, 1e-9);
	EXPECT_NEAR(firstTruth.y, -0.0320327, 1e-9);
	EXPECT_NEAR(firstTruth.phi, -0.354665, 1e-9);
}

TEST(CCarmenLogReader, freiburg079Corrected)
{
	const std::string file = gvgmap::obs::test::sharedFile(
	    "datasets/carmen/freiburg-079-corrected.log.gz");
	if (!std::filesystem::exists(file))
		GTEST_SKIP() << file << " not found: real-data test skipped";
	CCarmenLogReader::TOptions opt;
	opt.readOdometry = false;
	CCarmenLogReader r(file, opt);
	TInputItem it;
	size_t beams360 = 0;
	while (r.next(it))
	{
		auto s = std::dynamic_pointer_cast<CObservation2DRangeScan>(it.obs);
		ASSERT_TRUE(s);
		if (s->getScanSize() == 360)
			beams360++;
	}
	EXPECT_FALSE(r.partial()) << r.error();
	EXPECT_EQ(r.scansRead(), 4791u);
	EXPECT_EQ(beams360, 4791u);
	EXPECT_EQ(r.odometryRead(), 0u);
	EXPECT_TRUE(r.warnings().empty()) << r.warnings()[0];
}
