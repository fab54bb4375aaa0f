/* gvgmap: an arc of the hybrid metric-topological map (a path between two
 * places, with the metric relation between them). */
#pragma once

#include <gvgmap/topo/annotations.h>
#include <mrpt/poses/CPosePDFGaussian.h>
#include <mrpt/serialization/CSerializable.h>

#include <cstdint>

namespace gvgmap::topo
{
class CTopoArc : public mrpt::serialization::CSerializable
{
	DEFINE_SERIALIZABLE(CTopoArc, gvgmap::topo)
public:
	CTopoArc() = default;
	CTopoArc(
	    uint32_t id_, uint32_t from_, uint32_t to_,
	    const mrpt::poses::CPosePDFGaussian& rel)
	    : id(id_), from(from_), to(to_), relPose(rel)
	{
	}

	uint32_t id = 0;            //!< unique in its map; do not change once added
	uint32_t from = 0, to = 0;  //!< node ids
	mrpt::poses::CPosePDFGaussian relPose;  //!< `to` pose in the `from` frame
	/** Shared by copies of the arc; null entries are not stored. */
	TAnnotations annotations;

	/** The annotation of class T, or nullptr if the arc has none. */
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
