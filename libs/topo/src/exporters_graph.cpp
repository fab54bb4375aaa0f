/* Pose-graph export of a GVG map (MRPT / g2o text format). */
#include <gvgmap/gvg/layout.h>
#include <gvgmap/topo/exporters.h>

#include <stdexcept>

#include "internal.h"

namespace gvgmap::topo
{
void writeMapGraph(const gvg::TGvgGraph& g, const std::string& path)
{
	mrpt::graphs::CNetworkOfPoses2DInf pg;
	try
	{
		pg = gvg::toPoseGraph(g);
	}
	catch (const std::exception& e)
	{
		throw std::runtime_error(
		    "Cannot write '" + path + "': " + internal::oneLine(e.what()));
	}
	internal::writeTextFileAtomically(
	    path,
	    [&](std::ostream& f)
	    {
		    // saveToTextFile() would use the stream's default 6 digits.
		    f.precision(15);
		    pg.writeAsText(f);
	    });
}

}  // namespace gvgmap::topo
