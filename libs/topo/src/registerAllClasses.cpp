#include <gvgmap/topo/CTopoMap.h>
#include <gvgmap/topo/annotations.h>
#include <gvgmap/topo/registerAllClasses.h>
#include <mrpt/core/initializer.h>
#include <mrpt/rtti/CObject.h>

namespace gvgmap::topo
{
void registerAllClasses()
{
	using mrpt::rtti::registerClass;
	registerClass(CLASS_ID(CTopoMap));
	registerClass(CLASS_ID(CTopoNode));
	registerClass(CLASS_ID(CTopoArc));
	registerClass(CLASS_ID(CAnnotationMeetPoint));
	registerClass(CLASS_ID(CAnnotationGvgPath));
	registerClass(CLASS_ID(CAnnotationLocalScan));
	registerClass(CLASS_ID(CAnnotationOpenSpace));
}
}  // namespace gvgmap::topo

MRPT_INITIALIZER(registerAllClasses_gvgmap_topo)
{
	gvgmap::topo::registerAllClasses();
}
