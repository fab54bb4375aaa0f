/* gvgmap topo: private helpers shared by the sources (not installed). */
#pragma once

#include <gvgmap/topo/annotations.h>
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

/** Runs `fill` on a stream to path+".tmp", then renames it onto path.
 * \exception std::runtime_error naming `path`; the tmp file is removed. */
void writeTextFileAtomically(
    const std::string& path, const std::function<void(std::ostream&)>& fill);

/** The gist of a (possibly multi-line, MRPT-stacked) exception message. */
std::string oneLine(const std::string& what);

}  // namespace gvgmap::topo::internal
