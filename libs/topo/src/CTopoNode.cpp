#include <gvgmap/topo/CTopoNode.h>
#include <mrpt/serialization/CArchive.h>

#include "internal.h"

IMPLEMENTS_SERIALIZABLE(
    CTopoNode, mrpt::serialization::CSerializable, gvgmap::topo)

namespace gvgmap::topo
{
uint8_t CTopoNode::serializeGetVersion() const
{
	return 0;
}

void CTopoNode::serializeTo(mrpt::serialization::CArchive& out) const
{
	out << id << label;
	internal::writePose(out, pose);
	internal::writeAnnotations(out, annotations);
}

void CTopoNode::serializeFrom(
    mrpt::serialization::CArchive& in, uint8_t version)
{
	switch (version)
	{
		case 0:
			in >> id >> label;
			pose = internal::readPose(in);
			annotations = internal::readAnnotations(in);
			break;
		default:
			MRPT_THROW_UNKNOWN_SERIALIZATION_VERSION(version);
	}
}

}  // namespace gvgmap::topo
