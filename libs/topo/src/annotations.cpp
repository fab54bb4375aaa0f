#include <gvgmap/topo/annotations.h>
#include <mrpt/serialization/CArchive.h>

#include <stdexcept>

#include "internal.h"

IMPLEMENTS_SERIALIZABLE(
    CAnnotationMeetPoint, mrpt::serialization::CSerializable, gvgmap::topo)
IMPLEMENTS_SERIALIZABLE(
    CAnnotationGvgPath, mrpt::serialization::CSerializable, gvgmap::topo)
IMPLEMENTS_SERIALIZABLE(
    CAnnotationLocalScan, mrpt::serialization::CSerializable, gvgmap::topo)
IMPLEMENTS_SERIALIZABLE(
    CAnnotationOpenSpace, mrpt::serialization::CSerializable, gvgmap::topo)

namespace gvgmap::topo
{
void setAnnotation(
    TAnnotations& list, const mrpt::serialization::CSerializable::Ptr& a)
{
	if (!a)
		throw std::invalid_argument("setAnnotation: null annotation");
	for (auto& x : list)
		if (x && x->GetRuntimeClass() == a->GetRuntimeClass())
		{
			x = a;
			return;
		}
	list.push_back(a);
}

// ---------------------------------------------------------------- MeetPoint
uint8_t CAnnotationMeetPoint::serializeGetVersion() const
{
	return 0;
}

void CAnnotationMeetPoint::serializeTo(mrpt::serialization::CArchive& out) const
{
	out << static_cast<uint8_t>(type) << degree;
	internal::writePose(out, odomPose);
	out << clearance << static_cast<uint32_t>(exits.size());
	for (const auto& e : exits)
		out << e.bearing << e.explored << e.edge;
	out << observations << visits << firstSeen;
	internal::writePose(out, truthPose);
	out << hasTruth;
}

void CAnnotationMeetPoint::serializeFrom(
    mrpt::serialization::CArchive& in, uint8_t version)
{
	switch (version)
	{
		case 0:
		{
			type = static_cast<laser::TMeetPointType>(in.ReadAs<uint8_t>());
			in >> degree;
			odomPose = internal::readPose(in);
			in >> clearance;
			const auto n = in.ReadAs<uint32_t>();
			exits.clear();
			for (uint32_t i = 0; i < n; i++)
			{
				gvg::TExit e;
				in >> e.bearing >> e.explored >> e.edge;
				exits.push_back(e);
			}
			in >> observations >> visits >> firstSeen;
			truthPose = internal::readPose(in);
			in >> hasTruth;
		}
		break;
		default:
			MRPT_THROW_UNKNOWN_SERIALIZATION_VERSION(version);
	}
}

// ------------------------------------------------------------------ GvgPath
uint8_t CAnnotationGvgPath::serializeGetVersion() const
{
	return 0;
}

void CAnnotationGvgPath::serializeTo(mrpt::serialization::CArchive& out) const
{
	out << length << widthProfile << static_cast<uint32_t>(polyline.size());
	for (const auto& p : polyline)
		out << p.x << p.y;
	out << revisit;
}

void CAnnotationGvgPath::serializeFrom(
    mrpt::serialization::CArchive& in, uint8_t version)
{
	switch (version)
	{
		case 0:
		{
			in >> length >> widthProfile;
			const auto n = in.ReadAs<uint32_t>();
			polyline.clear();
			for (uint32_t i = 0; i < n; i++)
			{
				mrpt::math::TPoint2D p;
				in >> p.x >> p.y;
				polyline.push_back(p);
			}
			in >> revisit;
		}
		break;
		default:
			MRPT_THROW_UNKNOWN_SERIALIZATION_VERSION(version);
	}
}

// ---------------------------------------------------------------- LocalScan
uint8_t CAnnotationLocalScan::serializeGetVersion() const
{
	return 0;
}

void CAnnotationLocalScan::serializeTo(mrpt::serialization::CArchive& out) const
{
	ASSERT_EQUAL_(xs.size(), ys.size());
	out << xs << ys;
}

void CAnnotationLocalScan::serializeFrom(
    mrpt::serialization::CArchive& in, uint8_t version)
{
	switch (version)
	{
		case 0:
			in >> xs >> ys;
			ASSERT_EQUAL_(xs.size(), ys.size());
			break;
		default:
			MRPT_THROW_UNKNOWN_SERIALIZATION_VERSION(version);
	}
}

// ---------------------------------------------------------------- OpenSpace
namespace
{
void writePolygon(
    mrpt::serialization::CArchive& out,
    const std::vector<mrpt::math::TPoint2D>& poly)
{
	out << static_cast<uint32_t>(poly.size());
	for (const auto& p : poly)
		out << p.x << p.y;
}

std::vector<mrpt::math::TPoint2D> readPolygon(mrpt::serialization::CArchive& in)
{
	std::vector<mrpt::math::TPoint2D> poly(in.ReadAs<uint32_t>());
	for (auto& p : poly)
		in >> p.x >> p.y;
	return poly;
}
}  // namespace

uint8_t CAnnotationOpenSpace::serializeGetVersion() const
{
	return 0;
}

void CAnnotationOpenSpace::serializeTo(mrpt::serialization::CArchive& out) const
{
	out << openSpaceId << area;
	writePolygon(out, outline);
	out << static_cast<uint32_t>(holes.size());
	for (const auto& h : holes)
		writePolygon(out, h);
}

void CAnnotationOpenSpace::serializeFrom(
    mrpt::serialization::CArchive& in, uint8_t version)
{
	switch (version)
	{
		case 0:
		{
			in >> openSpaceId >> area;
			outline = readPolygon(in);
			holes.resize(in.ReadAs<uint32_t>());
			for (auto& h : holes)
				h = readPolygon(in);
		}
		break;
		default:
			MRPT_THROW_UNKNOWN_SERIALIZATION_VERSION(version);
	}
}

}  // namespace gvgmap::topo
