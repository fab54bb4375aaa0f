/* gvgmap: registration of the gvgmap::obs classes in MRPT's class registry.
 * libgvgmap-plugin.so calls it from an MRPT_INITIALIZER when it is loaded;
 * calling it again is harmless. */
#pragma once

namespace gvgmap::obs
{
/** Registers CObservationGvgScanFeatures and CObservationGvgMeetPoint with
 * mrpt::rtti::registerClass(), so that archives can read them back by name
 * ("gvgmap::obs::CObservationGvgScanFeatures" or without the namespace). */
void registerAllClasses();

}  // namespace gvgmap::obs
