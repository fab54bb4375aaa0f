#include <gvgmap/obs/CObservationGvgMeetPoint.h>
#include <mrpt/core/bits_math.h>
#include <mrpt/core/format.h>
#include <mrpt/serialization/CArchive.h>

#include <ostream>

#include "serialize_types.h"

using namespace gvgmap::obs;

IMPLEMENTS_SERIALIZABLE(
    CObservationGvgMeetPoint, mrpt::obs::CObservation, gvgmap::obs)

uint8_t CObservationGvgMeetPoint::serializeGetVersion() const
{
	return 0;
}

void CObservationGvgMeetPoint::serializeTo(
    mrpt::serialization::CArchive& out) const
{
	// CObservation (MRPT 2.5.8) serializes nothing of its own:
	out << timestamp << sensorLabel;
	out << sensorPose;
	detail::write(out, meetPoint);
}

void CObservationGvgMeetPoint::serializeFrom(
    mrpt::serialization::CArchive& in, uint8_t version)
{
	switch (version)
	{
		case 0:
		{
			in >> timestamp >> sensorLabel;
			in >> sensorPose;
			meetPoint = gvgmap::gvg::TMeetPoint();
			detail::read(in, meetPoint);
		}
		break;
		default:
			MRPT_THROW_UNKNOWN_SERIALIZATION_VERSION(version);
	};
}

void CObservationGvgMeetPoint::getDescriptionAsText(std::ostream& o) const
{
	CObservation::getDescriptionAsText(o);

	using mrpt::format;
	const auto& m = meetPoint;
	o << "Sensor pose on the robot: " << sensorPose.asString() << "\n\n";
	o << format(
	    "Meet-point #%u: %s, degree %u\n", static_cast<unsigned>(m.id),
	    gvgmap::laser::toString(m.type), static_cast<unsigned>(m.degree));
	o << format(
	    "  pose (odometry frame): x=%.3f m y=%.3f m yaw=%.2f deg\n", m.pose.x,
	    m.pose.y, mrpt::RAD2DEG(m.pose.phi));
	o << format(
	    "  map pose:              x=%.3f m y=%.3f m yaw=%.2f deg\n",
	    m.mapPose.x, m.mapPose.y, mrpt::RAD2DEG(m.mapPose.phi));
	if (m.hasTruth)
		o << format(
		    "  ground truth:          x=%.3f m y=%.3f m yaw=%.2f deg\n",
		    m.truthPose.x, m.truthPose.y, mrpt::RAD2DEG(m.truthPose.phi));
	else
		o << "  ground truth:          none\n";
	o << format(
	    "  clearance=%.3f m observations=%u visits=%u first seen=%.3f s\n",
	    m.clearance, static_cast<unsigned>(m.observations),
	    static_cast<unsigned>(m.visits), m.firstSeen);
	o << "Exits: " << m.exits.size() << "\n";
	for (size_t i = 0; i < m.exits.size(); i++)
	{
		const auto& e = m.exits[i];
		o << format(
		    "  %3u bearing=%8.2f deg %-10s edge=%d\n", static_cast<unsigned>(i),
		    mrpt::RAD2DEG(e.bearing), e.explored ? "explored" : "unexplored",
		    static_cast<int>(e.edge));
	}
}

std::string CObservationGvgMeetPoint::exportTxtHeader() const
{
	return mrpt::format(
	    "%10s %6s %8s %14s %14s %14s %14s %14s %14s %14s %10s", "ID", "TYPE",
	    "DEGREE", "X_M", "Y_M", "YAW_RAD", "MAP_X_M", "MAP_Y_M", "MAP_YAW_RAD",
	    "CLEARANCE_M", "UNEXPLORED");
}

std::string CObservationGvgMeetPoint::exportTxtDataRow() const
{
	const auto& m = meetPoint;
	unsigned unexplored = 0;
	for (const auto& e : m.exits)
		if (!e.explored)
			unexplored++;
	return mrpt::format(
	    "%10u %6d %8u %14.5f %14.5f %14.5f %14.5f %14.5f %14.5f %14.5f %10u",
	    static_cast<unsigned>(m.id), static_cast<int>(m.type),
	    static_cast<unsigned>(m.degree), m.pose.x, m.pose.y, m.pose.phi,
	    m.mapPose.x, m.mapPose.y, m.mapPose.phi, m.clearance, unexplored);
}
