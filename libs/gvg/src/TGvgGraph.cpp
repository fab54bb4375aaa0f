#include <gvgmap/gvg/TGvgGraph.h>

namespace gvgmap::gvg
{
size_t TGvgGraph::countUnexploredExits() const
{
	size_t n = 0;
	for (const auto& nd : nodes)
		for (const auto& e : nd.exits)
			if (!e.explored)
				n++;
	return n;
}
}  // namespace gvgmap::gvg
