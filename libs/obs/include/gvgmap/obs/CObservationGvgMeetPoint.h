/* gvgmap: a confirmed meet-point (a GVG node, Hayet et al. IROS 2002,
 * section 2 and figure 1) as an MRPT observation. The GVG builder emits one
 * when it confirms a meet-point, so that an annotated rawlog carries the
 * nodes at the time they were found. */
#pragma once

#include <gvgmap/gvg/TGvgGraph.h>
#include <mrpt/obs/CObservation.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/serialization/CSerializable.h>

namespace gvgmap::obs
{
/** One confirmed meet-point: id, type, degree, poses, clearance, exits.
 *
 * Serialization (version 0): timestamp, sensorLabel, sensorPose, then every
 * field of gvg::TMeetPoint.
 */
class CObservationGvgMeetPoint : public mrpt::obs::CObservation
{
	DEFINE_SERIALIZABLE(CObservationGvgMeetPoint, gvgmap::obs)

public:
	CObservationGvgMeetPoint() = default;

	gvgmap::gvg::TMeetPoint meetPoint;
	/** Pose of the sensor the meet-point was detected with (robot frame). */
	mrpt::poses::CPose3D sensorPose;

	void getSensorPose(mrpt::poses::CPose3D& out_sensorPose) const override
	{
		out_sensorPose = sensorPose;
	}
	void setSensorPose(const mrpt::poses::CPose3D& newSensorPose) override
	{
		sensorPose = newSensorPose;
	}
	using mrpt::obs::CObservation::getSensorPose;
	using mrpt::obs::CObservation::setSensorPose;

	void getDescriptionAsText(std::ostream& o) const override;

	/** rawlog-edit --export-txt: one row per meet-point. */
	bool exportTxtSupported() const override { return true; }
	std::string exportTxtHeader() const override;
	std::string exportTxtDataRow() const override;
};

}  // namespace gvgmap::obs
