/* gvgmap: a node of the hybrid metric-topological map (a place). */
#pragma once

#include <gvgmap/topo/annotations.h>
#include <mrpt/math/TPose2D.h>
#include <mrpt/serialization/CSerializable.h>

#include <cstdint>
#include <string>
#include <utility>

namespace gvgmap::topo
{
class CTopoNode : public mrpt::serialization::CSerializable
{
	DEFINE_SERIALIZABLE(CTopoNode, gvgmap::topo)
public:
	CTopoNode() = default;
	CTopoNode(uint32_t id_, std::string label_, const mrpt::math::TPose2D& p)
	    : id(id_), label(std::move(label_)), pose(p)
	{
	}

	uint32_t id = 0;           //!< unique in its map; do not change once added
	std::string label;         //!< free text for humans
	mrpt::math::TPose2D pose;  //!< map frame
	/** Shared by copies of the node; null entries are not stored. */
	TAnnotations annotations;

	/** The annotation of class T, or nullptr if the node has none. */
	template <class T>
	typename T::Ptr getAnnotation() const
	{
		return findAnnotation<T>(annotations);
	}
	/** Replaces the annotation of the same class, or adds it. */
	void setAnnotation(const mrpt::serialization::CSerializable::Ptr& a)
	{
		topo::setAnnotation(annotations, a);
	}
};

}  // namespace gvgmap::topo
