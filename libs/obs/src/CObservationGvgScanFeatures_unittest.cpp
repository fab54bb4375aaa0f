#include <gtest/gtest.h>
#include <gvgmap/obs/CObservationGvgScanFeatures.h>
#include <gvgmap/obs/registerClasses.h>
#include <mrpt/core/Clock.h>
#include <mrpt/io/CMemoryStream.h>
#include <mrpt/rtti/CObject.h>
#include <mrpt/serialization/CArchive.h>

#include <sstream>

#include "unittest_helpers.h"

using gvgmap::obs::CObservationGvgScanFeatures;

namespace
{
CObservationGvgScanFeatures::Ptr sampleObs()
{
	auto o = CObservationGvgScanFeatures::Create();
	o->timestamp = mrpt::Clock::fromDouble(1137834225.973760);
	o->sensorLabel = "GVG_FEATURES";
	o->sourceSensorLabel = "LASER_FRONT";
	o->sensorPose = mrpt::poses::CPose3D(0.2, -0.05, 0.3, 0.1, 0, 0);
	o->features = gvgmap::obs::test::sampleFeatures();
	return o;
}
}  // namespace

TEST(CObservationGvgScanFeatures, serializationRoundTrip)
{
	const auto a = sampleObs();
	mrpt::io::CMemoryStream buf;
	auto arch = mrpt::serialization::archiveFrom(buf);
	arch << *a;
	buf.Seek(0);
	mrpt::serialization::CSerializable::Ptr read;
	arch >> read;
	const auto b = std::dynamic_pointer_cast<CObservationGvgScanFeatures>(read);
	ASSERT_TRUE(b);

	EXPECT_EQ(b->timestamp, a->timestamp);
	EXPECT_EQ(b->sensorLabel, "GVG_FEATURES");
	EXPECT_EQ(b->sourceSensorLabel, "LASER_FRONT");
	EXPECT_NEAR(b->sensorPose.x(), 0.2, 1e-12);
	EXPECT_NEAR(b->sensorPose.y(), -0.05, 1e-12);
	EXPECT_NEAR(b->sensorPose.z(), 0.3, 1e-12);
	EXPECT_NEAR(b->sensorPose.yaw(), 0.1, 1e-12);

	const auto& fa = a->features;
	const auto& fb = b->features;
	ASSERT_EQ(fb.segments.size(), 2u);
	for (size_t i = 0; i < 2; i++)
	{
		const auto &s = fa.segments[i], &t = fb.segments[i];
		EXPECT_EQ(t.p0, s.p0);
		EXPECT_EQ(t.p1, s.p1);
		EXPECT_EQ(t.theta, s.theta);
		EXPECT_EQ(t.rho, s.rho);
		EXPECT_EQ(t.cov, s.cov);
		EXPECT_EQ(t.rmse, s.rmse);
		EXPECT_EQ(t.firstPoint, s.firstPoint);
		EXPECT_EQ(t.lastPoint, s.lastPoint);
		EXPECT_EQ(t.end0, s.end0);
		EXPECT_EQ(t.end1, s.end1);
	}
	EXPECT_EQ(fb.segments[0].cov(0, 1), -2e-5);
	EXPECT_EQ(fb.segments[1].end1, gvgmap::laser::TEndpointType::Real);

	EXPECT_TRUE(fb.corridor.valid);
	EXPECT_EQ(fb.corridor.width, 2.375);
	EXPECT_EQ(fb.corridor.offset, -0.125);
	EXPECT_EQ(fb.corridor.heading, 0.0625);
	EXPECT_EQ(fb.corridor.cov, fa.corridor.cov);
	EXPECT_EQ(fb.corridor.cov(1, 2), 1e-5 * 6);
	EXPECT_EQ(fb.corridor.wall1, 1);
	EXPECT_EQ(fb.corridor.wall2, 0);
	EXPECT_EQ(fb.corridor.scansTracked, 17u);

	ASSERT_EQ(fb.events.size(), 2u);
	for (size_t i = 0; i < 2; i++)
	{
		const auto &e = fa.events[i], &f = fb.events[i];
		EXPECT_EQ(f.kind, e.kind);
		EXPECT_EQ(f.side, e.side);
		EXPECT_EQ(f.position, e.position);
		EXPECT_EQ(f.resume, e.resume);
		EXPECT_EQ(f.gap, e.gap);
		EXPECT_EQ(f.along, e.along);
	}
	EXPECT_EQ(fb.events[0].kind, gvgmap::laser::TWallEventKind::Discontinuity);
	EXPECT_EQ(fb.events[1].side, -1);

	ASSERT_EQ(fb.hypotheses.size(), 2u);
	for (size_t i = 0; i < 2; i++)
	{
		const auto &h = fa.hypotheses[i], &g = fb.hypotheses[i];
		EXPECT_EQ(g.type, h.type);
		EXPECT_EQ(g.position, h.position);
		EXPECT_EQ(g.distance, h.distance);
		EXPECT_EQ(g.confidence, h.confidence);
	}
	EXPECT_EQ(
	    fb.hypotheses[0].type, gvgmap::laser::TMeetPointType::TJunctionRight);
}

TEST(CObservationGvgScanFeatures, emptyRoundTripResetsOldContents)
{
	// Reading into an existing object replaces all of its features:
	CObservationGvgScanFeatures empty;
	empty.sensorLabel = "E";
	mrpt::io::CMemoryStream buf;
	auto arch = mrpt::serialization::archiveFrom(buf);
	arch << empty;
	buf.Seek(0);
	auto target = sampleObs();
	arch.ReadObject(target.get());
	EXPECT_EQ(target->sensorLabel, "E");
	EXPECT_TRUE(target->features.segments.empty());
	EXPECT_TRUE(target->features.events.empty());
	EXPECT_TRUE(target->features.hypotheses.empty());
	EXPECT_FALSE(target->features.corridor.valid);
	EXPECT_EQ(target->features.corridor.wall1, -1);
	EXPECT_EQ(target->sourceSensorLabel, "");
}

TEST(CObservationGvgScanFeatures, truncatedStreamThrows)
{
	mrpt::io::CMemoryStream buf;
	auto arch = mrpt::serialization::archiveFrom(buf);
	arch << *sampleObs();
	const auto n = buf.getTotalBytesCount();
	mrpt::io::CMemoryStream cut;
	cut.assignMemoryNotOwn(buf.getRawBufferData(), n / 2);
	auto archCut = mrpt::serialization::archiveFrom(cut);
	mrpt::serialization::CSerializable::Ptr read;
	EXPECT_ANY_THROW(archCut >> read);
}

TEST(CObservationGvgScanFeatures, registeredByName)
{
	gvgmap::obs::registerAllClasses();  // idempotent
	const auto* id =
	    mrpt::rtti::findRegisteredClass("CObservationGvgScanFeatures");
	ASSERT_NE(id, nullptr);
	EXPECT_EQ(id, CLASS_ID(CObservationGvgScanFeatures));
	EXPECT_STREQ(id->className, "gvgmap::obs::CObservationGvgScanFeatures");
	const auto obj =
	    mrpt::rtti::classFactory("gvgmap::obs::CObservationGvgScanFeatures");
	ASSERT_TRUE(obj);
	EXPECT_TRUE(
	    std::dynamic_pointer_cast<CObservationGvgScanFeatures>(obj) != nullptr);
	EXPECT_TRUE(id->derivedFrom(CLASS_ID(mrpt::obs::CObservation)));
}

TEST(CObservationGvgScanFeatures, sensorPoseAccessors)
{
	CObservationGvgScanFeatures o;
	o.setSensorPose(mrpt::poses::CPose3D(1, 2, 3, 0.5, 0, 0));
	mrpt::poses::CPose3D p;
	o.getSensorPose(p);
	EXPECT_EQ(p.x(), 1);
	EXPECT_EQ(p.y(), 2);
	EXPECT_EQ(p.z(), 3);
	EXPECT_NEAR(p.yaw(), 0.5, 1e-12);
	EXPECT_NEAR(o.sensorPose.yaw(), 0.5, 1e-12);
}

TEST(CObservationGvgScanFeatures, descriptionAsText)
{
	const auto o = sampleObs();
	std::ostringstream ss;
	o->getDescriptionAsText(ss);
	const std::string s = ss.str();
	// The base class part first:
	EXPECT_EQ(s.find("Timestamp (UTC)"), 0u) << s;
	EXPECT_NE(s.find("Sensor label: 'GVG_FEATURES'"), std::string::npos);
	EXPECT_NE(
	    s.find("ClassName: gvgmap::obs::CObservationGvgScanFeatures"),
	    std::string::npos);
	EXPECT_NE(s.find("Source sensor label: 'LASER_FRONT'"), std::string::npos);
	EXPECT_NE(s.find("Segments: 2"), std::string::npos) << s;
	// Segment 0: p0, p1, length (3.2596), rmse, end types:
	EXPECT_NE(s.find("(   1.500,  -1.250)"), std::string::npos) << s;
	EXPECT_NE(s.find("(   4.750,  -1.000)"), std::string::npos) << s;
	EXPECT_NE(s.find("3.260"), std::string::npos) << s;
	EXPECT_NE(s.find("0.0125"), std::string::npos) << s;
	EXPECT_NE(s.find("occluded"), std::string::npos) << s;
	EXPECT_NE(s.find("Corridor: valid"), std::string::npos) << s;
	EXPECT_NE(s.find("width=2.375 m offset=-0.125 m"), std::string::npos) << s;
	EXPECT_NE(s.find("tracked for 17 scans"), std::string::npos) << s;
	EXPECT_NE(s.find("Events: 2"), std::string::npos) << s;
	EXPECT_NE(s.find("discontinuity"), std::string::npos) << s;
	EXPECT_NE(s.find("gap=1.500 m"), std::string::npos) << s;
	EXPECT_NE(s.find("Hypotheses: 2"), std::string::npos) << s;
	EXPECT_NE(s.find("t_junction_right"), std::string::npos) << s;
	EXPECT_NE(s.find("confidence=0.75"), std::string::npos) << s;
	EXPECT_NE(s.find("crossing"), std::string::npos) << s;
	EXPECT_EQ(o->asString(), s);
}

TEST(CObservationGvgScanFeatures, exportTxt)
{
	const auto o = sampleObs();
	ASSERT_TRUE(o->exportTxtSupported());
	std::istringstream hdr(o->exportTxtHeader()), row(o->exportTxtDataRow());
	std::vector<std::string> names, values;
	for (std::string w; hdr >> w;)
		names.push_back(w);
	for (std::string w; row >> w;)
		values.push_back(w);
	ASSERT_EQ(names.size(), 10u);
	ASSERT_EQ(values.size(), names.size());
	EXPECT_EQ(names[0], "SEGMENTS");
	EXPECT_EQ(values[0], "2");
	EXPECT_EQ(values[1], "1");
	EXPECT_EQ(values[2], "2.37500");
	EXPECT_EQ(values[3], "-0.12500");
	EXPECT_EQ(values[5], "2");  // both walls
	EXPECT_EQ(values[6], "2");
	EXPECT_EQ(values[7], "2");
	// The most confident hypothesis: t_junction_right (enum value 5), 0.75
	EXPECT_EQ(values[8], "5");
	EXPECT_EQ(values[9], "0.75000");
	EXPECT_EQ(o->exportTxtHeader().find('\n'), std::string::npos);
	EXPECT_EQ(o->exportTxtDataRow().find('\n'), std::string::npos);
}
