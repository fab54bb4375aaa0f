#include <gvgmap/obs/CObservationGvgScanFeatures.h>
#include <mrpt/core/bits_math.h>
#include <mrpt/core/format.h>
#include <mrpt/serialization/CArchive.h>

#include <cmath>
#include <ostream>

#include "serialize_types.h"

using namespace gvgmap::obs;

IMPLEMENTS_SERIALIZABLE(
    CObservationGvgScanFeatures, mrpt::obs::CObservation, gvgmap::obs)

uint8_t CObservationGvgScanFeatures::serializeGetVersion() const
{
	return 0;
}

void CObservationGvgScanFeatures::serializeTo(
    mrpt::serialization::CArchive& out) const
{
	// CObservation (MRPT 2.5.8) serializes nothing of its own:
	out << timestamp << sensorLabel;
	out << sensorPose;
	out << sourceSensorLabel;
	detail::write(out, features);
}

void CObservationGvgScanFeatures::serializeFrom(
    mrpt::serialization::CArchive& in, uint8_t version)
{
	switch (version)
	{
		case 0:
		{
			in >> timestamp >> sensorLabel;
			in >> sensorPose;
			in >> sourceSensorLabel;
			features = gvgmap::laser::TScanFeatures();
			detail::read(in, features);
		}
		break;
		default:
			MRPT_THROW_UNKNOWN_SERIALIZATION_VERSION(version);
	};
}

namespace
{
std::string sideName(int side)
{
	return side > 0 ? "left" : (side < 0 ? "right" : "none");
}

double stdDev(double variance)
{
	return std::sqrt(std::max(0.0, variance));
}
}  // namespace

void CObservationGvgScanFeatures::getDescriptionAsText(std::ostream& o) const
{
	CObservation::getDescriptionAsText(o);

	using mrpt::format;
	o << "Source sensor label: '" << sourceSensorLabel << "'\n";
	o << "Sensor pose on the robot: " << sensorPose.asString() << "\n\n";

	const auto& f = features;
	o << "Segments: " << f.segments.size() << "\n";
	if (!f.segments.empty())
	{
		o << format(
		    "  %3s %19s %19s %8s %8s %8s %8s %9s %9s\n", "#", "p0 (x,y) [m]",
		    "p1 (x,y) [m]", "length", "rmse", "theta", "rho", "end0", "end1");
		for (size_t i = 0; i < f.segments.size(); i++)
		{
			const auto& s = f.segments[i];
			o << format(
			    "  %3u (%8.3f,%8.3f) (%8.3f,%8.3f) %8.3f %8.4f %7.2fd %8.3f "
			    "%9s %9s\n",
			    static_cast<unsigned>(i), s.p0.x, s.p0.y, s.p1.x, s.p1.y,
			    s.length(), s.rmse, mrpt::RAD2DEG(s.theta), s.rho,
			    gvgmap::laser::toString(s.end0),
			    gvgmap::laser::toString(s.end1));
		}
	}

	const auto& c = f.corridor;
	o << "\nCorridor: " << (c.valid ? "valid" : "not valid") << "\n";
	if (c.valid)
	{
		o << format(
		    "  width=%.3f m offset=%.3f m heading=%.2f deg walls: left=#%d "
		    "right=#%d, tracked for %u scans\n",
		    c.width, c.offset, mrpt::RAD2DEG(c.heading), c.wall1, c.wall2,
		    static_cast<unsigned>(c.scansTracked));
		o << format(
		    "  sigma: width=%.4f m offset=%.4f m heading=%.3f deg\n",
		    stdDev(c.cov(0, 0)), stdDev(c.cov(1, 1)),
		    mrpt::RAD2DEG(stdDev(c.cov(2, 2))));
	}

	o << "\nEvents: " << f.events.size() << "\n";
	for (size_t i = 0; i < f.events.size(); i++)
	{
		const auto& e = f.events[i];
		o << format(
		    "  %3u %-13s %-5s at (%.3f,%.3f) along=%.3f m",
		    static_cast<unsigned>(i), gvgmap::laser::toString(e.kind),
		    sideName(e.side).c_str(), e.position.x, e.position.y, e.along);
		if (e.kind == gvgmap::laser::TWallEventKind::Discontinuity)
			o << format(
			    " resumes at (%.3f,%.3f) gap=%.3f m", e.resume.x, e.resume.y,
			    e.gap);
		o << "\n";
	}

	o << "\nHypotheses: " << f.hypotheses.size() << "\n";
	for (size_t i = 0; i < f.hypotheses.size(); i++)
	{
		const auto& h = f.hypotheses[i];
		o << format(
		    "  %3u %-18s at (%.3f,%.3f) distance=%.3f m confidence=%.2f\n",
		    static_cast<unsigned>(i), gvgmap::laser::toString(h.type),
		    h.position.x, h.position.y, h.distance, h.confidence);
	}
}

std::string CObservationGvgScanFeatures::exportTxtHeader() const
{
	return mrpt::format(
	    "%10s %14s %14s %14s %14s %14s %10s %10s %14s %14s", "SEGMENTS",
	    "CORRIDOR_VALID", "WIDTH_M", "OFFSET_M", "HEADING_RAD", "WALLS",
	    "EVENTS", "HYPOTHESES", "BEST_HYP_TYPE", "BEST_HYP_CONF");
}

std::string CObservationGvgScanFeatures::exportTxtDataRow() const
{
	const auto& f = features;
	int bestType = -1;
	double bestConf = 0;
	for (const auto& h : f.hypotheses)
		if (bestType < 0 || h.confidence > bestConf)
		{
			bestType = static_cast<int>(h.type);
			bestConf = h.confidence;
		}
	const int walls =
	    (f.corridor.wall1 >= 0 ? 1 : 0) + (f.corridor.wall2 >= 0 ? 1 : 0);
	return mrpt::format(
	    "%10u %14d %14.5f %14.5f %14.5f %14d %10u %10u %14d %14.5f",
	    static_cast<unsigned>(f.segments.size()), f.corridor.valid ? 1 : 0,
	    f.corridor.width, f.corridor.offset, f.corridor.heading, walls,
	    static_cast<unsigned>(f.events.size()),
	    static_cast<unsigned>(f.hypotheses.size()), bestType, bestConf);
}
