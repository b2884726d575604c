#include "autonomy/nn/memory.hpp"

#include <cstdlib>  // defines __GLIBC__ on glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace mite::nn {

void retain_freed_memory() {
#if defined(__GLIBC__)
  // Blocks up to 32 MB (glibc's ceiling) come from the heap, and freeing never trims it below
  // 512 MB: a training process's working set stays mapped between steps.
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
#endif
}

}  // namespace mite::nn
