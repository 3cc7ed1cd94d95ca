#include "touchtrack/core/allocator.h"

#include <cstdlib>  // (defines __GLIBC__ with glibc)

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace touchtrack {

void KeepResidentSizeSteady() {
#if defined(__GLIBC__)
  constexpr int kMmapThresholdBytes = 1 << 20;
  mallopt(M_MMAP_THRESHOLD, kMmapThresholdBytes);
#endif
}

}  // namespace touchtrack
