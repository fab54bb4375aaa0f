#include <gtest/gtest.h>
#include <gvgmap/obs/CObservationGvgMeetPoint.h>
#include <mrpt/core/Clock.h>
#include <mrpt/io/CMemoryStream.h>
#include <mrpt/rtti/CObject.h>
#include <mrpt/serialization/CArchive.h>

#include <sstream>

#include "unittest_helpers.h"

using gvgmap::obs::CObservationGvgMeetPoint;

namespace
{
CObservationGvgMeetPoint::Ptr sampleObs()
{
	auto o = CObservationGvgMeetPoint::Create();
	o->timestamp = mrpt::Clock::fromDouble(1137834230.5);
	o->sensorLabel = "GVG_NODE";
	o->sensorPose = mrpt::poses::CPose3D(0.1, 0, 0.25, 0, 0, 0);
	o->meetPoint = gvgmap::obs::test::sampleMeetPoint();
	return o;
}
}  // namespace

TEST(CObservationGvgMeetPoint, serializationRoundTrip)
{
	const auto a = sampleObs();
	mrpt::io::CMemoryStream buf;
	auto arch = mrpt::serialization::archiveFrom(buf);
	arch << *a;
	buf.Seek(0);
	mrpt::serialization::CSerializable::Ptr read;
	arch >> read;
	const auto b = std::dynamic_pointer_cast<CObservationGvgMeetPoint>(read);
	ASSERT_TRUE(b);

	EXPECT_EQ(b->timestamp, a->timestamp);
	EXPECT_EQ(b->sensorLabel, "GVG_NODE");
	EXPECT_NEAR(b->sensorPose.x(), 0.1, 1e-12);
	EXPECT_NEAR(b->sensorPose.z(), 0.25, 1e-12);

	const auto& m = b->meetPoint;
	EXPECT_EQ(m.id, 42u);
	EXPECT_EQ(m.type, gvgmap::laser::TMeetPointType::TJunctionLeft);
	EXPECT_EQ(m.degree, 3u);
	EXPECT_EQ(m.pose, mrpt::math::TPose2D(12.5, -3.25, 1.5));
	EXPECT_EQ(m.mapPose, mrpt::math::TPose2D(12.25, -3.0, 1.4375));
	EXPECT_EQ(m.clearance, 1.125);
	ASSERT_EQ(m.exits.size(), 3u);
	EXPECT_EQ(m.exits[0].bearing, 0.0);
	EXPECT_TRUE(m.exits[0].explored);
	EXPECT_EQ(m.exits[0].edge, 7);
	EXPECT_EQ(m.exits[1].bearing, 1.5);
	EXPECT_FALSE(m.exits[1].explored);
	EXPECT_EQ(m.exits[1].edge, -1);
	EXPECT_EQ(m.exits[2].bearing, -3.0);
	EXPECT_EQ(m.exits[2].edge, 8);
	EXPECT_EQ(m.observations, 23u);
	EXPECT_EQ(m.visits, 2u);
	EXPECT_EQ(m.firstSeen, 1137834230.5);
	EXPECT_EQ(m.truthPose, mrpt::math::TPose2D(12.0, -3.5, 1.25));
	EXPECT_TRUE(m.hasTruth);
}

TEST(CObservationGvgMeetPoint, corruptTypeIsRejected)
{
	auto a = sampleObs();
	mrpt::io::CMemoryStream buf;
	auto arch = mrpt::serialization::archiveFrom(buf);
	arch << *a;
	// The type byte follows the uint32 id, right after the CPose3D; find it
	// by its value (TJunctionLeft = 4) after the id 42:
	auto* bytes = static_cast<uint8_t*>(buf.getRawBufferData());
	const size_t n = buf.getTotalBytesCount();
	size_t pos = 0;
	for (size_t i = 0; i + 4 < n; i++)
		if (bytes[i] == 42 && bytes[i + 1] == 0 && bytes[i + 2] == 0 &&
		    bytes[i + 3] == 0 && bytes[i + 4] == 4)
			pos = i + 4;
	ASSERT_GT(pos, 0u);
	bytes[pos] = 200;
	buf.Seek(0);
	mrpt::serialization::CSerializable::Ptr read;
	EXPECT_ANY_THROW(arch >> read);
}

TEST(CObservationGvgMeetPoint, registeredByName)
{
	const auto* id =
	    mrpt::rtti::findRegisteredClass("CObservationGvgMeetPoint");
	ASSERT_NE(id, nullptr);
	EXPECT_EQ(id, CLASS_ID(CObservationGvgMeetPoint));
	EXPECT_STREQ(id->className, "gvgmap::obs::CObservationGvgMeetPoint");
	// No clash with MRPT's own observation classes:
	const auto* visual =
	    mrpt::rtti::findRegisteredClass("CObservationVisualLandmarks");
	if (visual)
		EXPECT_NE(visual, id);
}

TEST(CObservationGvgMeetPoint, descriptionAsText)
{
	const auto o = sampleObs();
	const std::string s = o->asString();
	EXPECT_EQ(s.find("Timestamp (UTC)"), 0u) << s;
	EXPECT_NE(s.find("Sensor label: 'GVG_NODE'"), std::string::npos) << s;
	EXPECT_NE(
	    s.find("Meet-point #42: t_junction_left, degree 3"), std::string::npos)
	    << s;
	EXPECT_NE(s.find("x=12.500 m y=-3.250 m yaw=85.94 deg"), std::string::npos)
	    << s;
	EXPECT_NE(
	    s.find("clearance=1.125 m observations=23 visits=2"), std::string::npos)
	    << s;
	EXPECT_NE(s.find("Exits: 3"), std::string::npos) << s;
	EXPECT_NE(s.find("unexplored edge=-1"), std::string::npos) << s;
}

TEST(CObservationGvgMeetPoint, exportTxt)
{
	const auto o = sampleObs();
	ASSERT_TRUE(o->exportTxtSupported());
	std::istringstream hdr(o->exportTxtHeader()), row(o->exportTxtDataRow());
	std::vector<std::string> names, values;
	for (std::string w; hdr >> w;)
		names.push_back(w);
	for (std::string w; row >> w;)
		values.push_back(w);
	ASSERT_EQ(names.size(), 11u);
	ASSERT_EQ(values.size(), names.size());
	EXPECT_EQ(values[0], "42");
	EXPECT_EQ(values[1], "4");
	EXPECT_EQ(values[2], "3");
	EXPECT_EQ(values[3], "12.50000");
	EXPECT_EQ(values[9], "1.12500");
	EXPECT_EQ(values[10], "1");  // one unexplored exit
}
