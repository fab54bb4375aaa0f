#include "serialize_types.h"

#include <mrpt/core/exceptions.h>

#include <cstdint>
#include <vector>

namespace gvgmap::obs::detail
{
namespace
{
template <typename ENUM>
void writeEnum(CArchive& out, ENUM v)
{
	out << static_cast<uint8_t>(v);
}

/** Reads an enum stored as uint8_t, refusing values above `last`. */
template <typename ENUM>
ENUM readEnum(CArchive& in, ENUM last, const char* what)
{
	uint8_t v = 0;
	in >> v;
	if (v > static_cast<uint8_t>(last))
		THROW_EXCEPTION_FMT(
		    "Invalid %s value %u in stream", what, static_cast<unsigned>(v));
	return static_cast<ENUM>(v);
}

template <typename T>
void writeVector(CArchive& out, const std::vector<T>& v)
{
	out << static_cast<uint32_t>(v.size());
	for (const auto& e : v)
		write(out, e);
}

template <typename T>
void readVector(CArchive& in, std::vector<T>& v, const char* what)
{
	uint32_t n = 0;
	in >> n;
	if (n > kMaxElements)
		THROW_EXCEPTION_FMT(
		    "Corrupt stream: %u %s (more than %u)", static_cast<unsigned>(n),
		    what, static_cast<unsigned>(kMaxElements));
	v.assign(n, T());
	for (auto& e : v)
		read(in, e);
}

template <std::size_t R, std::size_t C>
void writeMatrix(CArchive& out, const mrpt::math::CMatrixFixed<double, R, C>& m)
{
	for (std::size_t r = 0; r < R; r++)
		for (std::size_t c = 0; c < C; c++)
			out << m(r, c);
}

template <std::size_t R, std::size_t C>
void readMatrix(CArchive& in, mrpt::math::CMatrixFixed<double, R, C>& m)
{
	for (std::size_t r = 0; r < R; r++)
		for (std::size_t c = 0; c < C; c++)
			in >> m(r, c);
}
}  // namespace

void write(CArchive& out, const mrpt::math::TPoint2D& p)
{
	out << p.x << p.y;
}
void read(CArchive& in, mrpt::math::TPoint2D& p)
{
	in >> p.x >> p.y;
}

void write(CArchive& out, const mrpt::math::TPose2D& p)
{
	out << p.x << p.y << p.phi;
}
void read(CArchive& in, mrpt::math::TPose2D& p)
{
	in >> p.x >> p.y >> p.phi;
}

void write(CArchive& out, const laser::TLineSegment& s)
{
	write(out, s.p0);
	write(out, s.p1);
	out << s.theta << s.rho;
	writeMatrix(out, s.cov);
	out << s.rmse << s.firstPoint << s.lastPoint;
	writeEnum(out, s.end0);
	writeEnum(out, s.end1);
}

void read(CArchive& in, laser::TLineSegment& s)
{
	read(in, s.p0);
	read(in, s.p1);
	in >> s.theta >> s.rho;
	readMatrix(in, s.cov);
	in >> s.rmse >> s.firstPoint >> s.lastPoint;
	s.end0 = readEnum(in, laser::TEndpointType::Open, "TEndpointType");
	s.end1 = readEnum(in, laser::TEndpointType::Open, "TEndpointType");
}

void write(CArchive& out, const laser::TCorridorEstimate& c)
{
	out << c.valid << c.width << c.offset << c.heading;
	writeMatrix(out, c.cov);
	out << static_cast<int32_t>(c.wall1) << static_cast<int32_t>(c.wall2)
	    << c.scansTracked;
}

void read(CArchive& in, laser::TCorridorEstimate& c)
{
	in >> c.valid >> c.width >> c.offset >> c.heading;
	readMatrix(in, c.cov);
	int32_t w1 = -1, w2 = -1;
	in >> w1 >> w2 >> c.scansTracked;
	c.wall1 = w1;
	c.wall2 = w2;
}

void write(CArchive& out, const laser::TWallEvent& e)
{
	writeEnum(out, e.kind);
	out << static_cast<int32_t>(e.side);
	write(out, e.position);
	write(out, e.resume);
	out << e.gap << e.along;
}

void read(CArchive& in, laser::TWallEvent& e)
{
	e.kind = readEnum(in, laser::TWallEventKind::End, "TWallEventKind");
	int32_t side = 0;
	in >> side;
	e.side = side;
	read(in, e.position);
	read(in, e.resume);
	in >> e.gap >> e.along;
}

void write(CArchive& out, const laser::TMeetPointHypothesis& h)
{
	writeEnum(out, h.type);
	write(out, h.position);
	out << h.distance << h.confidence;
}

void read(CArchive& in, laser::TMeetPointHypothesis& h)
{
	h.type =
	    readEnum(in, laser::TMeetPointType::ObstacleBlocking, "TMeetPointType");
	read(in, h.position);
	in >> h.distance >> h.confidence;
}

void write(CArchive& out, const laser::TScanFeatures& f)
{
	writeVector(out, f.segments);
	write(out, f.corridor);
	writeVector(out, f.events);
	writeVector(out, f.hypotheses);
}

void read(CArchive& in, laser::TScanFeatures& f)
{
	readVector(in, f.segments, "segments");
	read(in, f.corridor);
	readVector(in, f.events, "events");
	readVector(in, f.hypotheses, "hypotheses");
}

void write(CArchive& out, const gvg::TExit& e)
{
	out << e.bearing << e.explored << e.edge;
}

void read(CArchive& in, gvg::TExit& e)
{
	in >> e.bearing >> e.explored >> e.edge;
}

void write(CArchive& out, const gvg::TMeetPoint& m)
{
	out << m.id;
	writeEnum(out, m.type);
	out << m.degree;
	write(out, m.pose);
	write(out, m.mapPose);
	out << m.clearance;
	writeVector(out, m.exits);
	out << m.observations << m.visits << m.firstSeen;
	write(out, m.truthPose);
	out << m.hasTruth;
}

void read(CArchive& in, gvg::TMeetPoint& m)
{
	in >> m.id;
	m.type =
	    readEnum(in, laser::TMeetPointType::ObstacleBlocking, "TMeetPointType");
	in >> m.degree;
	read(in, m.pose);
	read(in, m.mapPose);
	in >> m.clearance;
	readVector(in, m.exits, "exits");
	in >> m.observations >> m.visits >> m.firstSeen;
	read(in, m.truthPose);
	in >> m.hasTruth;
}

}  // namespace gvgmap::obs::detail
