/* gvgmap: the laser front-end output of one scan (Hayet et al. IROS 2002,
 * section 2: segments, corridor/wall tracking, events, meet-point
 * hypotheses of figure 1) as an MRPT observation, so that it can be stored
 * in rawlogs next to the scan it was extracted from and browsed with stock
 * MRPT tools (RawLogViewer, rawlog-edit) once libgvgmap-plugin.so is loaded.
 */
#pragma once

#include <gvgmap/laser/types.h>
#include <mrpt/obs/CObservation.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/serialization/CSerializable.h>

#include <string>

namespace gvgmap::obs
{
/** Features extracted from one 2D laser scan.
 *
 * Geometry in `features` is in the robot frame (see gvgmap/laser/types.h);
 * `sensorPose` is the pose of the laser on the robot, copied from the scan.
 *
 * Serialization (version 0): timestamp, sensorLabel, sensorPose,
 * sourceSensorLabel, then every field of laser::TScanFeatures.
 */
class CObservationGvgScanFeatures : public mrpt::obs::CObservation
{
	DEFINE_SERIALIZABLE(CObservationGvgScanFeatures, gvgmap::obs)

public:
	CObservationGvgScanFeatures() = default;

	/** Segments, corridor estimate, wall events, meet-point hypotheses. */
	gvgmap::laser::TScanFeatures features;
	/** sensorLabel of the CObservation2DRangeScan this was extracted from */
	std::string sourceSensorLabel;
	/** Pose of the laser on the robot (robot frame). */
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

	/** Base info, then tables of segments, the corridor, events and
	 * hypotheses (this is what RawLogViewer shows). */
	void getDescriptionAsText(std::ostream& o) const override;

	/** rawlog-edit --export-txt: one summary row per observation. */
	bool exportTxtSupported() const override { return true; }
	std::string exportTxtHeader() const override;
	std::string exportTxtDataRow() const override;
};

}  // namespace gvgmap::obs
