/* gvgmap: typed annotations attached to the nodes and arcs of a CTopoMap.
 * Any CSerializable can be an annotation: a new kind (e.g. a landmark) is a
 * new class registered in registerAllClasses(), with no change to the map.
 * Each class keeps its own serialization version. */
#pragma once

#include <gvgmap/gvg/TGvgGraph.h>
#include <gvgmap/laser/types.h>
#include <mrpt/math/TPoint2D.h>
#include <mrpt/math/TPose2D.h>
#include <mrpt/serialization/CSerializable.h>

#include <cstdint>
#include <memory>
#include <type_traits>
#include <vector>

namespace gvgmap::topo
{
using TAnnotations = std::vector<mrpt::serialization::CSerializable::Ptr>;

/** First annotation of class T (or derived from it), nullptr if none. */
template <class T>
typename T::Ptr findAnnotation(const TAnnotations& list)
{
	static_assert(
	    std::is_base_of_v<mrpt::serialization::CSerializable, T>,
	    "annotations are CSerializable");
	for (const auto& a : list)
		if (auto p = std::dynamic_pointer_cast<T>(a); p)
			return p;
	return nullptr;
}

/** Replaces the annotation of the very same class as `a`, or appends it.
 * \exception std::invalid_argument if `a` is null. */
void setAnnotation(
    TAnnotations& list, const mrpt::serialization::CSerializable::Ptr& a);

/** Node annotation: the GVG meet-point behind a topological node. */
class CAnnotationMeetPoint : public mrpt::serialization::CSerializable
{
	DEFINE_SERIALIZABLE(CAnnotationMeetPoint, gvgmap::topo)
public:
	laser::TMeetPointType type = laser::TMeetPointType::Unknown;
	uint32_t degree = 0;            //!< number of GVG branches
	mrpt::math::TPose2D odomPose;   //!< odometry frame
	double clearance = 0;           //!< distance to the nearest obstacles [m]
	std::vector<gvg::TExit> exits;  //!< bearings in the odometry frame
	uint32_t observations = 0;      //!< scans that supported it
	uint32_t visits = 0;            //!< times the robot passed by
	double firstSeen = 0;           //!< timestamp [s]
	mrpt::math::TPose2D truthPose;  //!< ground truth, valid if hasTruth
	bool hasTruth = false;
};

/** Arc annotation: the GVG path the robot travelled between two nodes. */
class CAnnotationGvgPath : public mrpt::serialization::CSerializable
{
	DEFINE_SERIALIZABLE(CAnnotationGvgPath, gvgmap::topo)
public:
	double length = 0;                 //!< travelled GVG length [m]
	std::vector<double> widthProfile;  //!< corridor width along it [m]
	std::vector<mrpt::math::TPoint2D> polyline;  //!< from-node frame [m]
	bool revisit = false;                        //!< closes a loop
};

/** Node annotation: the laser scan seen at the node, as a 2D point cloud in
 * the node frame (xs[i], ys[i]) [m]. */
class CAnnotationLocalScan : public mrpt::serialization::CSerializable
{
	DEFINE_SERIALIZABLE(CAnnotationLocalScan, gvgmap::topo)
public:
	std::vector<float> xs, ys;

	size_t size() const { return xs.size(); }
};

/** Node annotation: the open space (hall, room) an open_space meet-point
 * lies in, on every node of it (gvg::TOpenSpace). Outlines in this node's
 * frame (its odometry pose) [m]. */
class CAnnotationOpenSpace : public mrpt::serialization::CSerializable
{
	DEFINE_SERIALIZABLE(CAnnotationOpenSpace, gvgmap::topo)
public:
	uint32_t openSpaceId = 0;  //!< shared by the nodes of one open space
	double area = 0;           //!< [m^2] free area
	std::vector<mrpt::math::TPoint2D> outline;  //!< counter-clockwise
	std::vector<std::vector<mrpt::math::TPoint2D>> holes;
};

}  // namespace gvgmap::topo
