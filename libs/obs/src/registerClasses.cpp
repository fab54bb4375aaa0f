#include <gvgmap/obs/CObservationGvgMeetPoint.h>
#include <gvgmap/obs/CObservationGvgScanFeatures.h>
#include <gvgmap/obs/registerClasses.h>
#include <mrpt/core/initializer.h>
#include <mrpt/rtti/CObject.h>

void gvgmap::obs::registerAllClasses()
{
	using namespace gvgmap::obs;
	mrpt::rtti::registerClass(CLASS_ID(CObservationGvgScanFeatures));
	mrpt::rtti::registerClass(CLASS_ID(CObservationGvgMeetPoint));
}

// Runs when libgvgmap-plugin.so is loaded (linked or dlopen()ed by MRPT
// apps with -p / -l), so that archives can create our classes by name.
MRPT_INITIALIZER(gvgmap_obs_register)
{
	gvgmap::obs::registerAllClasses();
}
