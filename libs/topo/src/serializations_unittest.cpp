/* Every topo class written to and read back from a memory archive. */
#include <gtest/gtest.h>
#include <gvgmap/topo/CTopoMap.h>
#include <gvgmap/topo/annotations.h>
#include <gvgmap/topo/registerAllClasses.h>
#include <mrpt/io/CMemoryStream.h>
#include <mrpt/rtti/CObject.h>
#include <mrpt/serialization/CArchive.h>

#include <cstring>
#include <map>
#include <set>

#include "topo_test_utils.h"

using namespace gvgmap::topo;

namespace
{
/** Writes `o` as a full object and reads it back through the class
 * registry, as a file reader would. */
template <class T>
typename T::Ptr roundTrip(const T& o)
{
	mrpt::io::CMemoryStream buf;
	auto ar = mrpt::serialization::archiveFrom(buf);
	ar << o;
	buf.Seek(0);
	auto obj = ar.ReadObject();
	EXPECT_EQ(buf.getPosition(), buf.getTotalBytesCount());
	auto p = mrpt::ptr_cast<T>::from(obj);
	EXPECT_TRUE(p) << "read back as "
	               << (obj ? obj->GetRuntimeClass()->className : "null");
	return p;
}

CAnnotationMeetPoint::Ptr sampleMeetPoint()
{
	auto a = CAnnotationMeetPoint::Create();
	a->type = gvgmap::laser::TMeetPointType::TJunctionRight;
	a->degree = 3;
	a->odomPose = {4.5, -1.25, 2.0};
	a->clearance = 1.375;
	a->exits = {{0.5, true, 7}, {-1.5, false, -1}, {3.0, true, 2}};
	a->observations = 42;
	a->visits = 3;
	a->firstSeen = 1234.5;
	a->truthPose = {4.25, -1.0, 1.9};
	a->hasTruth = true;
	return a;
}
}  // namespace

TEST(TopoSerialization, AnnotationMeetPoint)
{
	const auto a = sampleMeetPoint();
	const auto b = roundTrip(*a);
	ASSERT_TRUE(b);
	EXPECT_EQ(b->type, gvgmap::laser::TMeetPointType::TJunctionRight);
	EXPECT_EQ(b->degree, 3u);
	EXPECT_EQ(b->odomPose, mrpt::math::TPose2D(4.5, -1.25, 2.0));
	EXPECT_EQ(b->clearance, 1.375);
	ASSERT_EQ(b->exits.size(), 3u);
	EXPECT_EQ(b->exits[0].bearing, 0.5);
	EXPECT_TRUE(b->exits[0].explored);
	EXPECT_EQ(b->exits[0].edge, 7);
	EXPECT_EQ(b->exits[1].bearing, -1.5);
	EXPECT_FALSE(b->exits[1].explored);
	EXPECT_EQ(b->exits[1].edge, -1);
	EXPECT_EQ(b->exits[2].edge, 2);
	EXPECT_EQ(b->observations, 42u);
	EXPECT_EQ(b->visits, 3u);
	EXPECT_EQ(b->firstSeen, 1234.5);
	EXPECT_EQ(b->truthPose, mrpt::math::TPose2D(4.25, -1.0, 1.9));
	EXPECT_TRUE(b->hasTruth);
}

TEST(TopoSerialization, AnnotationGvgPath)
{
	CAnnotationGvgPath a;
	a.length = 12.75;
	a.widthProfile = {1.5, 1.625, 2.25, 1.5};
	a.polyline = {{0, 0}, {2.5, 0.125}, {5.0, -0.25}};
	a.revisit = true;
	const auto b = roundTrip(a);
	ASSERT_TRUE(b);
	EXPECT_EQ(b->length, 12.75);
	EXPECT_EQ(b->widthProfile, std::vector<double>({1.5, 1.625, 2.25, 1.5}));
	ASSERT_EQ(b->polyline.size(), 3u);
	EXPECT_EQ(b->polyline[1], mrpt::math::TPoint2D(2.5, 0.125));
	EXPECT_EQ(b->polyline[2], mrpt::math::TPoint2D(5.0, -0.25));
	EXPECT_TRUE(b->revisit);
}

TEST(TopoSerialization, AnnotationLocalScan)
{
	CAnnotationLocalScan a;
	a.xs = {1.0f, 2.5f, -0.75f};
	a.ys = {0.0f, -1.25f, 3.5f};
	const auto b = roundTrip(a);
	ASSERT_TRUE(b);
	EXPECT_EQ(b->size(), 3u);
	EXPECT_EQ(b->xs, a.xs);
	EXPECT_EQ(b->ys, a.ys);

	CAnnotationLocalScan bad;
	bad.xs = {1.0f};
	mrpt::io::CMemoryStream buf;
	auto ar = mrpt::serialization::archiveFrom(buf);
	EXPECT_ANY_THROW(ar << bad);
}

TEST(TopoSerialization, AnnotationOpenSpace)
{
	CAnnotationOpenSpace a;
	a.openSpaceId = 3;
	a.area = 115.75;
	a.outline = {{0, 0}, {12, 0}, {12, 10}, {0, 10}};
	a.holes = {{{5.5, 4.5}, {5.5, 5.5}, {6.5, 5.5}}, {}};
	const auto b = roundTrip(a);
	ASSERT_TRUE(b);
	EXPECT_EQ(b->openSpaceId, 3u);
	EXPECT_EQ(b->area, 115.75);
	EXPECT_EQ(b->outline, a.outline);
	EXPECT_EQ(b->holes, a.holes);
}

TEST(TopoSerialization, TopoNodeWithAnnotations)
{
	CTopoNode n(17, "crossing \"A\"", {3.0, -4.0, 0.25});
	n.setAnnotation(sampleMeetPoint());
	auto scan = CAnnotationLocalScan::Create();
	scan->xs = {0.5f};
	scan->ys = {-0.5f};
	n.setAnnotation(scan);
	n.annotations.push_back(nullptr);  // not stored

	const auto m = roundTrip(n);
	ASSERT_TRUE(m);
	EXPECT_EQ(m->id, 17u);
	EXPECT_EQ(m->label, "crossing \"A\"");
	EXPECT_EQ(m->pose, mrpt::math::TPose2D(3.0, -4.0, 0.25));
	ASSERT_EQ(m->annotations.size(), 2u);
	const auto mp = m->getAnnotation<CAnnotationMeetPoint>();
	ASSERT_TRUE(mp);
	EXPECT_EQ(mp->observations, 42u);
	const auto sc = m->getAnnotation<CAnnotationLocalScan>();
	ASSERT_TRUE(sc);
	EXPECT_EQ(sc->xs, std::vector<float>({0.5f}));
	EXPECT_FALSE(m->getAnnotation<CAnnotationGvgPath>());
}

TEST(TopoSerialization, TopoArc)
{
	CTopoArc a(5, 2, 9, gvgmap::topo::test::gaussian(1.5, -2.0, 0.75, 0.02));
	auto path = CAnnotationGvgPath::Create();
	path->length = 4.0;
	a.setAnnotation(path);
	const auto b = roundTrip(a);
	ASSERT_TRUE(b);
	EXPECT_EQ(b->id, 5u);
	EXPECT_EQ(b->from, 2u);
	EXPECT_EQ(b->to, 9u);
	EXPECT_EQ(b->relPose.mean.x(), 1.5);
	EXPECT_EQ(b->relPose.mean.y(), -2.0);
	EXPECT_EQ(b->relPose.mean.phi(), 0.75);
	EXPECT_EQ(b->relPose.cov, a.relPose.cov);
	EXPECT_DOUBLE_EQ(b->relPose.cov(0, 1), 0.004);
	ASSERT_TRUE(b->getAnnotation<CAnnotationGvgPath>());
	EXPECT_EQ(b->getAnnotation<CAnnotationGvgPath>()->length, 4.0);
}

TEST(TopoSerialization, TopoMap)
{
	const auto m = CTopoMap::fromGraph(gvgmap::topo::test::makeGraph());
	const auto r = roundTrip(m);
	ASSERT_TRUE(r);
	EXPECT_EQ(r->nodes().size(), 3u);
	EXPECT_EQ(r->arcs().size(), 3u);
	gvgmap::topo::test::expectGraphEq(r->toGraph(), m.toGraph());
}

// A stream with a future version number must be refused, not misread.
TEST(TopoSerialization, UnknownVersionThrows)
{
	CAnnotationLocalScan a;
	a.xs = {1.0f};
	a.ys = {2.0f};
	mrpt::io::CMemoryStream buf;
	auto ar = mrpt::serialization::archiveFrom(buf);
	ar << a;
	// MRPT object header: (0x80 | name length), name, version byte.
	auto* bytes = static_cast<uint8_t*>(buf.getRawBufferData());
	const std::string name = CAnnotationLocalScan::className;
	ASSERT_EQ(bytes[0], 0x80 | name.size());
	ASSERT_EQ(0, std::memcmp(bytes + 1, name.data(), name.size()));
	ASSERT_EQ(bytes[1 + name.size()], 0);
	bytes[1 + name.size()] = 9;
	buf.Seek(0);
	try
	{
		ar.ReadObject();
		FAIL() << "no exception";
	}
	catch (const std::exception& e)
	{
		EXPECT_NE(
		    std::string(e.what()).find("unknown serialization version"),
		    std::string::npos)
		    << e.what();
	}
}

TEST(TopoAnnotations, GetMissingTypeIsNull)
{
	CTopoNode n;
	EXPECT_FALSE(n.getAnnotation<CAnnotationMeetPoint>());
	n.setAnnotation(CAnnotationLocalScan::Create());
	EXPECT_FALSE(n.getAnnotation<CAnnotationMeetPoint>());
	EXPECT_FALSE(n.getAnnotation<CAnnotationGvgPath>());
	EXPECT_TRUE(n.getAnnotation<CAnnotationLocalScan>());
	CTopoArc a;
	EXPECT_FALSE(a.getAnnotation<CAnnotationGvgPath>());
}

TEST(TopoAnnotations, SetReplacesSameClass)
{
	CTopoNode n;
	auto s1 = CAnnotationLocalScan::Create();
	auto s2 = CAnnotationLocalScan::Create();
	s2->xs = {1.0f};
	s2->ys = {1.0f};
	n.setAnnotation(s1);
	n.setAnnotation(sampleMeetPoint());
	n.setAnnotation(s2);
	ASSERT_EQ(n.annotations.size(), 2u);
	EXPECT_EQ(n.getAnnotation<CAnnotationLocalScan>(), s2);
	EXPECT_THROW(n.setAnnotation(nullptr), std::invalid_argument);
}

TEST(TopoRegistration, AllClassesRegisteredWithoutClash)
{
	registerAllClasses();  // again: harmless
	const char* ours[] = {
	    "CTopoMap",
	    "CTopoNode",
	    "CTopoArc",
	    "CAnnotationMeetPoint",
	    "CAnnotationGvgPath",
	    "CAnnotationLocalScan",
	    "CAnnotationOpenSpace"};
	std::map<std::string, int> shortNames;
	for (const auto* c : mrpt::rtti::getAllRegisteredClasses())
	{
		std::string s = c->className;
		if (const auto p = s.rfind("::"); p != std::string::npos)
			s = s.substr(p + 2);
		shortNames[s]++;
	}
	for (const char* c : ours)
	{
		const std::string full = std::string("gvgmap::topo::") + c;
		const auto* id = mrpt::rtti::findRegisteredClass(full, false);
		ASSERT_TRUE(id) << full;
		EXPECT_STREQ(id->className, full.c_str());
		EXPECT_TRUE(
		    id->derivedFrom(CLASS_ID(mrpt::serialization::CSerializable)));
		// MRPT resolves short names too: ours must not shadow MRPT's.
		EXPECT_EQ(shortNames[c], 1) << c;
	}
}
