#include <gtest/gtest.h>
#include <gvgmap/obs/CObservationGvgScanFeatures.h>
#include <gvgmap/obs/CRawlogReader.h>
#include <mrpt/core/Clock.h>
#include <mrpt/img/CImage.h>
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/io/CFileOutputStream.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/serialization/CArchive.h>

#include <filesystem>
#include <vector>

#include "unittest_helpers.h"

using gvgmap::obs::CRawlogReader;
using gvgmap::obs::TInputItem;
using mrpt::obs::CObservation2DRangeScan;

namespace
{
std::vector<TInputItem> readAll(CRawlogReader& r)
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

CObservation2DRangeScan::Ptr makeScan(double t, float r0)
{
	auto s = CObservation2DRangeScan::Create();
	s->sensorLabel = "LASER";
	s->timestamp = mrpt::Clock::fromDouble(t);
	s->aperture = static_cast<float>(M_PI);
	s->maxRange = 30.0f;
	s->sensorPose = mrpt::poses::CPose3D(0.25, 0, 0.4, 0, 0, 0);
	s->resizeScan(4);
	for (size_t i = 0; i < 4; i++)
	{
		s->setScanRange(i, r0 + 0.5f * i);
		s->setScanRangeValidity(i, i != 2);
	}
	return s;
}

mrpt::obs::CActionCollection makeAction(const mrpt::poses::CPose2D& inc)
{
	mrpt::obs::CActionRobotMovement2D mv;
	mrpt::obs::CActionRobotMovement2D::TMotionModelOptions opts;
	mv.computeFromOdometry(inc, opts);
	mrpt::obs::CActionCollection acts;
	acts.insert(mv);
	return acts;
}

std::vector<uint8_t> decompress(const std::string& file)
{
	mrpt::io::CFileGZInputStream in(file);
	std::vector<uint8_t> all;
	uint8_t buf[1 << 16];
	for (size_t n; (n = in.Read(buf, sizeof(buf))) > 0 && n <= sizeof(buf);)
		all.insert(all.end(), buf, buf + n);
	return all;
}
}  // namespace

TEST(CRawlogReader, observationsLayoutReadsBackTheSameObservations)
{
	gvgmap::obs::test::TempDir dir("rawlog1");
	const std::string file = dir.file("obs.rawlog");
	auto scan = makeScan(100.0, 1.25f);
	auto odo = mrpt::obs::CObservationOdometry::Create();
	odo->sensorLabel = "ODOMETRY";
	odo->timestamp = mrpt::Clock::fromDouble(100.5);
	odo->odometry = mrpt::poses::CPose2D(1.0, -2.0, 0.5);
	auto feat = gvgmap::obs::CObservationGvgScanFeatures::Create();
	feat->sensorLabel = "GVG_FEATURES";
	feat->timestamp = mrpt::Clock::fromDouble(100.0);
	feat->sourceSensorLabel = "LASER";
	feat->features = gvgmap::obs::test::sampleFeatures();
	{
		mrpt::io::CFileGZOutputStream f(file);
		auto arch = mrpt::serialization::archiveFrom(f);
		arch << *scan << *odo << *feat;
	}

	CRawlogReader r(file);
	EXPECT_EQ(r.formatName(), "rawlog");
	const auto items = readAll(r);
	EXPECT_FALSE(r.partial()) << r.error();
	ASSERT_EQ(items.size(), 3u);
	EXPECT_EQ(r.itemsRead(), 3u);
	EXPECT_EQ(r.objectsRead(), 3u);
	EXPECT_TRUE(r.sawObservationsLayout());
	EXPECT_FALSE(r.sawSensoryFrameLayout());
	EXPECT_TRUE(r.imagesDirectory().empty());
	for (size_t i = 0; i < 3; i++)
	{
		EXPECT_EQ(items[i].objectIndex, i);
		EXPECT_FALSE(items[i].sensoryFrame);
		EXPECT_FALSE(items[i].actions);
		EXPECT_FALSE(items[i].hasOdometryIncrement);
		EXPECT_FALSE(items[i].hasTruth);
	}

	const auto s =
	    std::dynamic_pointer_cast<CObservation2DRangeScan>(items[0].obs);
	ASSERT_TRUE(s);
	EXPECT_EQ(s->sensorLabel, "LASER");
	EXPECT_EQ(s->timestamp, scan->timestamp);
	ASSERT_EQ(s->getScanSize(), 4u);
	EXPECT_FLOAT_EQ(s->getScanRange(3), 2.75f);
	EXPECT_FALSE(s->getScanRangeValidity(2));
	EXPECT_NEAR(s->sensorPose.x(), 0.25, 1e-9);

	const auto o = std::dynamic_pointer_cast<mrpt::obs::CObservationOdometry>(
	    items[1].obs);
	ASSERT_TRUE(o);
	EXPECT_EQ(o->sensorLabel, "ODOMETRY");
	EXPECT_EQ(o->timestamp, odo->timestamp);
	EXPECT_EQ(o->odometry, odo->odometry);

	const auto g =
	    std::dynamic_pointer_cast<gvgmap::obs::CObservationGvgScanFeatures>(
	        items[2].obs);
	ASSERT_TRUE(g);
	EXPECT_EQ(g->sensorLabel, "GVG_FEATURES");
	EXPECT_EQ(g->timestamp, feat->timestamp);
	EXPECT_EQ(g->sourceSensorLabel, "LASER");
	EXPECT_EQ(g->features.segments.size(), 2u);
	EXPECT_EQ(g->features.hypotheses.size(), 2u);
}

TEST(CRawlogReader, sensoryFrameLayoutKeepsFramesAndIncrements)
{
	gvgmap::obs::test::TempDir dir("rawlog2");
	const std::string file = dir.file("sf.rawlog");
	const mrpt::poses::CPose2D inc1(0.5, 0, 0.1), inc2(0.25, 0.125, 0),
	    inc3(0.5, 0, -0.2);
	{
		mrpt::io::CFileOutputStream f(file);  // not gzipped
		auto arch = mrpt::serialization::archiveFrom(f);
		mrpt::obs::CSensoryFrame sf1, empty, sf3;
		sf1.insert(makeScan(1.0, 1.0f));
		auto odo = mrpt::obs::CObservationOdometry::Create();
		odo->timestamp = mrpt::Clock::fromDouble(3.0);
		sf3.insert(makeScan(3.0, 2.0f));
		sf3.insert(odo);
		arch << makeAction(inc1) << sf1 << makeAction(inc2) << empty
		     << makeAction(inc3) << sf3;
	}
	CRawlogReader r(file);
	const auto items = readAll(r);
	EXPECT_FALSE(r.partial()) << r.error();
	ASSERT_EQ(items.size(), 3u);
	EXPECT_EQ(r.objectsRead(), 6u);
	EXPECT_TRUE(r.sawSensoryFrameLayout());
	EXPECT_FALSE(r.sawObservationsLayout());

	EXPECT_EQ(items[0].objectIndex, 1u);
	EXPECT_EQ(items[0].indexInFrame, 0u);
	ASSERT_TRUE(items[0].sensoryFrame);
	EXPECT_EQ(items[0].sensoryFrame->size(), 1u);
	ASSERT_TRUE(items[0].actions);
	ASSERT_TRUE(items[0].hasOdometryIncrement);
	EXPECT_NEAR(items[0].odometryIncrement.x(), 0.5, 1e-9);
	EXPECT_NEAR(items[0].odometryIncrement.phi(), 0.1, 1e-9);

	// The empty frame's increment is composed into the next one:
	const auto inc23 = inc2 + inc3;
	EXPECT_EQ(items[1].objectIndex, 5u);
	EXPECT_EQ(items[1].indexInFrame, 0u);
	ASSERT_TRUE(items[1].hasOdometryIncrement);
	EXPECT_NEAR(items[1].odometryIncrement.x(), inc23.x(), 1e-9);
	EXPECT_NEAR(items[1].odometryIncrement.y(), inc23.y(), 1e-9);
	EXPECT_NEAR(items[1].odometryIncrement.phi(), -0.2, 1e-9);
	EXPECT_TRUE(
	    std::dynamic_pointer_cast<CObservation2DRangeScan>(items[1].obs));

	EXPECT_EQ(items[2].objectIndex, 5u);
	EXPECT_EQ(items[2].indexInFrame, 1u);
	EXPECT_FALSE(items[2].hasOdometryIncrement);
	EXPECT_EQ(items[2].sensoryFrame, items[1].sensoryFrame);
	EXPECT_EQ(items[2].actions, items[1].actions);
	EXPECT_TRUE(std::dynamic_pointer_cast<mrpt::obs::CObservationOdometry>(
	    items[2].obs));
}

TEST(CRawlogReader, unknownClassStopsWithError)
{
	gvgmap::obs::test::TempDir dir("rawlog3");
	const std::string file = dir.file("unknown.rawlog");
	{
		mrpt::io::CFileOutputStream f(file);
		auto arch = mrpt::serialization::archiveFrom(f);
		arch << *makeScan(1.0, 1.0f);
		// A well-formed object of a class nobody registered:
		const std::string name = "CObservationNobodyKnows";
		const uint8_t len = static_cast<uint8_t>(0x80 | name.size());
		const uint8_t version = 0, payload = 7, endFlag = 0x88;
		f.Write(&len, 1);
		f.Write(name.data(), name.size());
		f.Write(&version, 1);
		f.Write(&payload, 1);
		f.Write(&endFlag, 1);
		arch << *makeScan(2.0, 1.0f);
	}
	CRawlogReader r(file);
	const auto items = readAll(r);
	ASSERT_EQ(items.size(), 1u);
	EXPECT_TRUE(r.partial());
	EXPECT_EQ(r.error().rfind(file + ": object #1: ", 0), 0u) << r.error();
	EXPECT_TRUE(contains(r.error(), "CObservationNobodyKnows")) << r.error();
	EXPECT_TRUE(contains(r.error(), "not registered")) << r.error();
	EXPECT_EQ(r.error().find('\n'), std::string::npos);
	TInputItem it;
	EXPECT_FALSE(r.next(it));
}

TEST(CRawlogReader, imagesDirectoryBesideTheFile)
{
	EXPECT_EQ(
	    CRawlogReader::imagesDirectoryFor("/data/run 1/a.rawlog"),
	    "/data/run 1/a_Images");
	EXPECT_EQ(
	    CRawlogReader::imagesDirectoryFor("/data/b.rawlog.gz"),
	    "/data/b_Images");

	gvgmap::obs::test::TempDir dir("rawlog4");
	const std::string file = dir.file("with_images.rawlog");
	{
		mrpt::io::CFileGZOutputStream f(file);
		auto arch = mrpt::serialization::archiveFrom(f);
		arch << *makeScan(1.0, 1.0f);
	}
	std::filesystem::create_directory(dir.file("with_images_Images"));
	const std::string before = mrpt::img::CImage::getImagesPathBase();
	{
		CRawlogReader r(file);
		EXPECT_EQ(r.imagesDirectory(), dir.file("with_images_Images"));
		EXPECT_EQ(
		    mrpt::img::CImage::getImagesPathBase(),
		    dir.file("with_images_Images"));
		EXPECT_EQ(readAll(r).size(), 1u);
	}
	mrpt::img::CImage::setImagesPathBase(before);
}

TEST(CRawlogReader, missingFileThrows)
{
	const std::string file = "/nonexistent/dir/no-such.rawlog";
	try
	{
		CRawlogReader r(file);
		FAIL() << "no exception";
	}
	catch (const std::runtime_error& e)
	{
		EXPECT_EQ(std::string(e.what()).rfind(file + ": cannot open", 0), 0u)
		    << e.what();
	}
}

TEST(CRawlogReader, senaTelecomLoop)
{
	const std::string file = gvgmap::obs::test::senaRawlog();
	if (!std::filesystem::exists(file))
		GTEST_SKIP() << file
		             << " not found (Debian package mrpt-common?): "
		                "real-data test skipped";
	CRawlogReader r(file);
	const auto items = readAll(r);
	EXPECT_FALSE(r.partial()) << r.error();
	EXPECT_TRUE(r.warnings().empty());
	EXPECT_TRUE(r.sawSensoryFrameLayout());
	EXPECT_FALSE(r.sawObservationsLayout());
	EXPECT_EQ(r.objectsRead(), 449u);
	// The file opens with a sensory frame that has no action before it,
	// then 224 action/frame pairs: 225 frames of one scan each.
	size_t scans = 0, increments = 0;
	for (const auto& it : items)
	{
		if (std::dynamic_pointer_cast<CObservation2DRangeScan>(it.obs))
			scans++;
		if (it.hasOdometryIncrement)
			increments++;
	}
	EXPECT_EQ(items.size(), 225u);
	EXPECT_EQ(scans, 225u);
	EXPECT_EQ(increments, 224u);

	ASSERT_FALSE(items.empty());
	EXPECT_EQ(items[0].objectIndex, 0u);
	EXPECT_FALSE(items[0].actions);
	EXPECT_FALSE(items[0].hasOdometryIncrement);
	ASSERT_TRUE(items[0].sensoryFrame);
	const auto s0 =
	    std::dynamic_pointer_cast<CObservation2DRangeScan>(items[0].obs);
	ASSERT_TRUE(s0);
	EXPECT_EQ(s0->getScanSize(), 361u);
	EXPECT_FLOAT_EQ(s0->getScanRange(0), 1.69f);
	EXPECT_FLOAT_EQ(s0->getScanRange(90), 15.71f);
	EXPECT_FLOAT_EQ(s0->maxRange, 80.0f);
	EXPECT_NEAR(s0->sensorPose.x(), 0.78, 1e-6);
	EXPECT_NEAR(s0->sensorPose.z(), 0.3, 1e-6);

	ASSERT_GE(items.size(), 2u);
	EXPECT_EQ(items[1].objectIndex, 2u);
	EXPECT_TRUE(items[1].actions);
	EXPECT_TRUE(items[1].hasOdometryIncrement);
	EXPECT_EQ(items.back().objectIndex, 448u);
}

TEST(CRawlogReader, truncatedSenaIsPartial)
{
	const std::string src = gvgmap::obs::test::senaRawlog();
	if (!std::filesystem::exists(src))
		GTEST_SKIP() << src << " not found: real-data test skipped";
	const auto bytes = decompress(src);
	ASSERT_EQ(bytes.size(), 498881u);

	gvgmap::obs::test::TempDir dir("rawlog5");
	const std::string file = dir.file("sena-cut.rawlog");
	{
		mrpt::io::CFileOutputStream f(file);
		f.Write(bytes.data(), bytes.size() * 6 / 10);
	}
	CRawlogReader r(file);
	const auto items = readAll(r);
	EXPECT_TRUE(r.partial());
	EXPECT_EQ(r.error().rfind(file + ": object #", 0), 0u) << r.error();
	EXPECT_EQ(r.error().find('\n'), std::string::npos) << r.error();
	EXPECT_TRUE(contains(r.error(), "sena-cut.rawlog")) << r.error();
	EXPECT_TRUE(contains(r.error(), "Cannot read")) << r.error();
	// The scans before the damage were all returned:
	EXPECT_EQ(items.size(), 135u);
	EXPECT_EQ(r.objectsRead(), 269u);
	EXPECT_TRUE(contains(
	    r.error(), "object #" + std::to_string(r.objectsRead()) + ": "))
	    << r.error();
	for (const auto& it : items)
		EXPECT_TRUE(std::dynamic_pointer_cast<CObservation2DRangeScan>(it.obs));
	TInputItem it;
	EXPECT_FALSE(r.next(it));
}
