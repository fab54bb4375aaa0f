#include <gvgmap/topo/CTopoArc.h>
#include <mrpt/serialization/CArchive.h>

#include "internal.h"

IMPLEMENTS_SERIALIZABLE(
    CTopoArc, mrpt::serialization::CSerializable, gvgmap::topo)

namespace gvgmap::topo
{
uint8_t CTopoArc::serializeGetVersion() const
{
	return 0;
}

void CTopoArc::serializeTo(mrpt::serialization::CArchive& out) const
{
	// Mean and full covariance by value: our format does not depend on
	// MRPT's own class versions.
	out << id << from << to;
	internal::writePose(out, relPose.mean.asTPose());
	for (int r = 0; r < 3; r++)
		for (int c = 0; c < 3; c++)
			out << relPose.cov(r, c);
	internal::writeAnnotations(out, annotations);
}

void CTopoArc::serializeFrom(mrpt::serialization::CArchive& in, uint8_t version)
{
	switch (version)
	{
		case 0:
			in >> id >> from >> to;
			relPose.mean = mrpt::poses::CPose2D(internal::readPose(in));
			for (int r = 0; r < 3; r++)
				for (int c = 0; c < 3; c++)
					in >> relPose.cov(r, c);
			annotations = internal::readAnnotations(in);
			break;
		default:
			MRPT_THROW_UNKNOWN_SERIALIZATION_VERSION(version);
	}
}

}  // namespace gvgmap::topo
