/* gvgmap: a memory budget for the apps that read files (gvgmap-build,
 * gvgmap-eval), so that a corrupt file ends with a clear error instead of
 * the kernel's OOM killer.
 *
 * MRPT deserialises a container by reading its length and resizing it
 * before reading the elements. A flipped byte in that length (a sensory
 * frame "holding" 10^9 actions) makes MRPT allocate element after element,
 * 21 GB before the read fails at the end of the file. Under the budget the
 * allocation fails early: std::bad_alloc, which the reader reports as a
 * damaged object, and what was read before is still written. */
#pragma once

#include <cstddef>

namespace gvgmap::apps
{
/** The budget: GVGMAP_MEMORY_LIMIT_MB if set (0 = none), else half of the
 * memory: the physical memory, or the container's cgroup limit if lower
 * ("max" there reads as no limit). */
std::size_t memoryBudgetBytes();

/** Caps this process's data segment (setrlimit RLIMIT_DATA: heap and
 * private mappings) at memoryBudgetBytes(). Call first thing in main(). */
void applyMemoryBudget();

}  // namespace gvgmap::apps
