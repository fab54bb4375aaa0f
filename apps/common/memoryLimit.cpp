#include "memoryLimit.h"

#include <sys/resource.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <new>

namespace gvgmap::apps
{
std::size_t memoryBudgetBytes()
{
	if (const char* mb = std::getenv("GVGMAP_MEMORY_LIMIT_MB"))
		return static_cast<std::size_t>(std::strtoull(mb, nullptr, 10)) << 20;
	const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGESIZE);
	if (pages <= 0 || size <= 0)
		return 0;
	std::size_t memory =
	    static_cast<std::size_t>(pages) * static_cast<std::size_t>(size);
	// In a container, its cgroup's limit (v2, then v1) is the memory there is.
	for (const char* f :
	     {"/sys/fs/cgroup/memory.max",
	      "/sys/fs/cgroup/memory/memory.limit_in_bytes"})
		if (std::ifstream in(f); in)
		{
			unsigned long long limit = 0;
			if (in >> limit && limit > 0 && limit < memory)
				memory = static_cast<std::size_t>(limit);
		}
	return memory / 2;
}

void applyMemoryBudget()
{
	const std::size_t budget = memoryBudgetBytes();
	if (budget == 0)
		return;
	rlimit lim{};
	if (getrlimit(RLIMIT_DATA, &lim) != 0)
		return;
	if (lim.rlim_max != RLIM_INFINITY && lim.rlim_max < budget)
		return;  // already stricter
	lim.rlim_cur = budget;
	setrlimit(RLIMIT_DATA, &lim);
}

}  // namespace gvgmap::apps

namespace mrpt
{
// Under a budget, allocations can fail. MRPT's aligned containers (a
// scan's ranges are an mrpt::aligned_std_vector) allocate through
// mrpt::aligned_malloc(), whose allocator uses a null result as it is and
// would crash; libmrpt-core exports the function and calls it through the
// PLT, so this definition in the executable takes its place (ELF symbol
// interposition). Same contract as MRPT's (mrpt/core/aligned_allocator.h:
// aligned_alloc() with the size rounded up to a multiple of the alignment),
// but it throws std::bad_alloc instead of returning null.
void* aligned_malloc(std::size_t size, std::size_t alignment)
{
	if (alignment != 0 && size % alignment != 0)
		size += alignment - size % alignment;
	if (void* p = std::aligned_alloc(alignment, size ? size : alignment))
		return p;
	throw std::bad_alloc();
}
}  // namespace mrpt
