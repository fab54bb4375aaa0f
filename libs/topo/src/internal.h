/* gvgmap topo: private helpers shared by the sources (not installed). */
#pragma once

#include <gvgmap/topo/annotations.h>
#include <gvgmap/topo/textIo.h>
#include <mrpt/math/TPose2D.h>
#include <mrpt/serialization/CArchive.h>

#include <functional>
#include <ostream>
#include <string>

namespace gvgmap::topo::internal
{
void writePose(
    mrpt::serialization::CArchive& out, const mrpt::math::TPose2D& p);
mrpt::math::TPose2D readPose(mrpt::serialization::CArchive& in);

/** Count, then each non-null annotation as a full object (class name and
 * version), so that any registered class can be read back. */
void writeAnnotations(
    mrpt::serialization::CArchive& out, const TAnnotations& list);
TAnnotations readAnnotations(mrpt::serialization::CArchive& in);

using topo::oneLine;
using topo::writeTextFileAtomically;

}  // namespace gvgmap::topo::internal
