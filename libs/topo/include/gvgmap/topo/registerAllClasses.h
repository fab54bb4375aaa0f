/* gvgmap: RTTI registration of the topo classes. IMPLEMENTS_SERIALIZABLE
 * alone does not register anything in MRPT 2.5.8; this runs automatically
 * when libgvgmap-topo.so is loaded, and may be called again safely. */
#pragma once

namespace gvgmap::topo
{
void registerAllClasses();
}
