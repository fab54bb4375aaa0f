/* gvgmap: laser-side plain data types (Hayet et al. IROS 2002, section 2).
 * All geometry is in the robot frame (x forward, y left, metres, radians)
 * unless stated otherwise. */
#pragma once

#include <cmath>

#include <mrpt/math/CMatrixFixed.h>
#include <mrpt/math/TPoint2D.h>

#include <cstdint>
#include <string>
#include <vector>

namespace gvgmap::laser
{
/** One valid laser return, already in the robot frame (sensorPose applied). */
struct TScanPoint
{
	double x = 0, y = 0;  //!< robot frame [m]
	double range = 0;     //!< measured range [m]
	double angle = 0;     //!< beam bearing in the robot frame [rad]
	int beam = 0;         //!< index of the beam in the original scan
};

/** A pre-filtered scan: valid returns ordered by increasing bearing
 * (right to left), whatever the scan's rightToLeft flag was. */
struct TFilteredScan
{
	std::vector<TScanPoint> points;
	size_t numBeams = 0;    //!< beams in the raw scan
	size_t numInvalid = 0;  //!< beams dropped (NaN, inf, <=0, max range, zone)
	double maxRange = 0;    //!< sensor max range [m]
	double aperture = 0;    //!< field of view [rad]
	double sensorX = 0, sensorY = 0;  //!< sensor position in the robot frame
	/** Per raw beam: how far the beam saw free space [m]: its range when
	 * valid, maxRange for no-echo returns (nothing within range), 0 when
	 * nothing is known (NaN, zero, exclusion zone). */
	std::vector<float> freeRange;
	double firstBeamBearing = 0;  //!< robot-frame bearing of raw beam 0 [rad]
	double beamStep = 0;  //!< bearing increment per raw beam [rad] (signed)

	/** Free distance seen from the sensor towards robot-frame bearing `a`
	 * (the smaller of the two nearest beams; 0 outside the field of view). */
	double freeRangeAt(double a) const;
	/** Beams in a full turn when the scan spans more than 180 deg (by more
	 * than half a beam, so that 180 deg scans keep their bounds), else 0:
	 * bearings more than half a turn from beam 0 then lie a turn on. */
	double beamsPerTurnIfWide() const;
};

/** Reliability of a segment end point (section 2 "events"). */
enum class TEndpointType : uint8_t
{
	Real = 0,      //!< a corner: the next segment starts right there
	Occluded = 1,  //!< the next beam is much nearer: hidden behind something
	Open = 2       //!< a range gap / invalid beams / end of the field of view
};
const char* toString(TEndpointType t);

/** A least-squares line segment: normal form x cos(theta) + y sin(theta) =
 * rho, end points are projections of the first/last inlier onto the line. */
struct TLineSegment
{
	mrpt::math::TPoint2D p0, p1;  //!< end points, p0 has the lower bearing
	double theta = 0;             //!< normal direction [rad]
	double rho = 0;  //!< distance of the line to the origin [m], >= 0
	mrpt::math::CMatrixDouble22 cov;         //!< covariance of (theta, rho)
	double rmse = 0;                         //!< fit residual [m]
	uint32_t firstPoint = 0, lastPoint = 0;  //!< indices in TFilteredScan
	TEndpointType end0 = TEndpointType::Open, end1 = TEndpointType::Open;

	double length() const { return (p1 - p0).norm(); }
	/** Unit direction p0 -> p1. */
	mrpt::math::TPoint2D direction() const;
	/** Signed distance of a point to the infinite line. */
	double signedDistance(const mrpt::math::TPoint2D& p) const;
	/** Distance of a point to the segment (not the line). */
	double distanceTo(const mrpt::math::TPoint2D& p) const;
};

/** The corridor model tracked by CWallTracker: the GVG edge is the bisector
 * of wall1 (left) and wall2 (right). */
struct TCorridorEstimate
{
	bool valid = false;
	double width = 0;    //!< distance between the two walls [m]
	double offset = 0;   //!< signed lateral distance robot -> bisector [m];
	                     //!< > 0 when the robot is left of the bisector
	double heading = 0;  //!< bisector direction in the robot frame [rad]
	mrpt::math::CMatrixDouble33
	    cov;         //!< covariance of (width, offset, heading)
	int wall1 = -1;  //!< index of the left wall segment in this scan, or -1
	int wall2 = -1;  //!< index of the right wall segment in this scan, or -1
	uint32_t scansTracked = 0;  //!< consecutive scans with a valid estimate
};

/** Events along a tracked wall (section 2). */
enum class TWallEventKind : uint8_t
{
	Discontinuity = 0,  //!< two segments of one wall, gap > threshold
	End = 1             //!< the wall ends (no continuation in sight)
};
const char* toString(TWallEventKind k);

struct TWallEvent
{
	TWallEventKind kind = TWallEventKind::End;
	int side = 0;  //!< +1: left wall (wall1), -1: right wall (wall2)
	mrpt::math::TPoint2D position;  //!< where the wall stops [m]
	mrpt::math::TPoint2D resume;    //!< where it resumes (discontinuity only)
	double gap = 0;                 //!< gap length [m] (discontinuity only)
	double along = 0;  //!< distance along the corridor from the robot [m]
};

/** The meet-point models of figure 1. */
enum class TMeetPointType : uint8_t
{
	Unknown = 0,
	Straight,           //!< (a) no meet-point: keep on the edge
	TurnLeft,           //!< L turn to the left
	TurnRight,          //!< L turn to the right
	TJunctionLeft,      //!< corridor goes on, a branch to the left
	TJunctionRight,     //!< corridor goes on, a branch to the right
	TJunctionEnd,       //!< corridor ends on a cross corridor (left and right)
	Crossing,           //!< four ways
	OpenSpace,          //!< opening into a room, hallway or door
	DeadEnd,            //!< (e) the corridor is closed ahead
	ObstacleAvoidable,  //!< (f) obstacle, corridor still passable
	ObstacleBlocking    //!< obstacle blocking the corridor: a dead end
};
const char* toString(TMeetPointType t);
/** Parses the strings printed by toString(); Unknown when not recognised. */
TMeetPointType meetPointTypeFromString(const std::string& s);

/** A meet-point hypothesis generated from the events ahead. */
struct TMeetPointHypothesis
{
	TMeetPointType type = TMeetPointType::Unknown;
	mrpt::math::TPoint2D position;  //!< predicted meet-point [m]
	double distance = 0;            //!< from the robot [m]
	double confidence = 0;          //!< in [0,1]
};

/** Everything the laser front-end extracts from one scan. */
struct TScanFeatures
{
	std::vector<TLineSegment> segments;
	TCorridorEstimate corridor;
	std::vector<TWallEvent> events;
	std::vector<TMeetPointHypothesis> hypotheses;
};

/** The direction of a line, modulo pi, in [-pi/2, pi/2] [rad]. */
inline double wrapHalfPi(double a)
{
	return a - M_PI * std::round(a / M_PI);
}

}  // namespace gvgmap::laser
