#include "rall/core/allocator_tuning.hpp"

#include <cstdlib>
#include <cstring>
#include <limits>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace rall::core {

bool keep_freed_memory_for_reuse() {
  const char* system = std::getenv("RALL_SYSTEM_MALLOC");
  if (system != nullptr && std::strcmp(system, "0") != 0) return false;
#if defined(__GLIBC__)
  // No mmap for large blocks, and no trimming of the heap's top until 2 GiB are free.
  const bool no_mmap = mallopt(M_MMAP_MAX, 0) == 1;
  const bool no_trim = mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max()) == 1;
  return no_mmap && no_trim;
#else
  return false;
#endif
}

}  // namespace rall::core
