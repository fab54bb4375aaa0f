/* gvgmap: the Generalized Voronoi Graph built from laser data (Hayet et al.
 * IROS 2002, section 2). Nodes are meet-points (points equidistant to at
 * least three obstacles), edges are GVG paths between them. Poses are in the
 * odometry frame ("local pose") and, after layout optimisation, in the
 * globally consistent map frame ("map pose"). */
#pragma once

#include <gvgmap/laser/types.h>
#include <mrpt/math/TPoint2D.h>
#include <mrpt/math/TPose2D.h>
#include <mrpt/poses/CPosePDFGaussian.h>

#include <cstdint>
#include <vector>

namespace gvgmap::gvg
{
/** One way out of a meet-point (the paper's "remaining paths"). */
struct TExit
{
	double bearing = 0;     //!< direction in the odometry frame [rad]
	bool explored = false;  //!< the robot arrived or left along it
	int32_t edge = -1;      //!< edge id leaving through this exit, -1 if none
};

struct TMeetPoint
{
	uint32_t id = 0;
	laser::TMeetPointType type = laser::TMeetPointType::Unknown;
	uint32_t degree = 0;          //!< number of GVG branches (== exits.size())
	mrpt::math::TPose2D pose;     //!< odometry frame; yaw = arrival heading
	mrpt::math::TPose2D mapPose;  //!< globally optimised layout
	double clearance = 0;         //!< distance to the nearest obstacles [m]
	std::vector<TExit> exits;
	uint32_t observations = 0;      //!< scans that supported it
	uint32_t visits = 0;            //!< times the robot passed by
	double firstSeen = 0;           //!< timestamp [s]
	mrpt::math::TPose2D truthPose;  //!< ground truth when the input has it
	bool hasTruth = false;
	int32_t openSpace = -1;  //!< TGvgGraph::openSpaces index, -1 if none
};

struct TGvgEdge
{
	uint32_t id = 0;
	uint32_t from = 0, to = 0;         //!< meet-point ids
	double length = 0;                 //!< travelled GVG length [m]
	std::vector<double> widthProfile;  //!< corridor width along it [m]
	std::vector<mrpt::math::TPoint2D> polyline;  //!< in the from-node frame
	mrpt::poses::CPosePDFGaussian relPose;       //!< to-node pose in from frame
	bool revisit = false;  //!< closes a loop (re-visit constraint)
};

/** An open space (hall, room) around open_space meet-points: the union of
 * the discs of radius open_space_clearance that fit in the free space the
 * laser saw, connected to the meet-points' own (see gvg/openSpaces.h). */
struct TOpenSpace
{
	uint32_t id = 0;
	uint32_t anchor = 0;          //!< node whose frame the outlines are in
	std::vector<uint32_t> nodes;  //!< open_space meet-points inside
	/** Boundary, counter-clockwise, in the anchor node's frame (its odometry
	 * pose) [m]: composed with its mapPose it is in the map frame. */
	std::vector<mrpt::math::TPoint2D> outline;
	/** Obstacles inside it (pillars, central blocks), same frame. */
	std::vector<std::vector<mrpt::math::TPoint2D>> holes;
	double area = 0;  //!< [m^2] free area (holes excluded)
};

struct TGvgGraph
{
	std::vector<TMeetPoint> nodes;       //!< index == id
	std::vector<TGvgEdge> edges;         //!< index == id
	std::vector<TOpenSpace> openSpaces;  //!< index == id

	const TMeetPoint* node(uint32_t id) const
	{
		return id < nodes.size() ? &nodes[id] : nullptr;
	}
	size_t countUnexploredExits() const;
};

}  // namespace gvgmap::gvg
