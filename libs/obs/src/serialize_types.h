/* gvgmap: private helpers writing/reading the laser and gvg plain structs
 * field by field into MRPT archives. The layouts are part of the version 0
 * format of CObservationGvgScanFeatures and CObservationGvgMeetPoint: change
 * them only together with a new serialization version of those classes. */
#pragma once

#include <gvgmap/gvg/TGvgGraph.h>
#include <gvgmap/laser/types.h>
#include <mrpt/math/TPoint2D.h>
#include <mrpt/math/TPose2D.h>
#include <mrpt/serialization/CArchive.h>

namespace gvgmap::obs::detail
{
using mrpt::serialization::CArchive;

void write(CArchive& out, const mrpt::math::TPoint2D& p);
void read(CArchive& in, mrpt::math::TPoint2D& p);
void write(CArchive& out, const mrpt::math::TPose2D& p);
void read(CArchive& in, mrpt::math::TPose2D& p);

void write(CArchive& out, const laser::TLineSegment& s);
void read(CArchive& in, laser::TLineSegment& s);
void write(CArchive& out, const laser::TCorridorEstimate& c);
void read(CArchive& in, laser::TCorridorEstimate& c);
void write(CArchive& out, const laser::TWallEvent& e);
void read(CArchive& in, laser::TWallEvent& e);
void write(CArchive& out, const laser::TMeetPointHypothesis& h);
void read(CArchive& in, laser::TMeetPointHypothesis& h);
void write(CArchive& out, const laser::TScanFeatures& f);
void read(CArchive& in, laser::TScanFeatures& f);

void write(CArchive& out, const gvg::TExit& e);
void read(CArchive& in, gvg::TExit& e);
void write(CArchive& out, const gvg::TMeetPoint& m);
void read(CArchive& in, gvg::TMeetPoint& m);

/** Largest element count accepted when reading a vector: a corrupt count
 * must raise an exception, not a huge allocation. */
constexpr uint32_t kMaxElements = 1u << 20;

}  // namespace gvgmap::obs::detail
