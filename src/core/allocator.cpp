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
  // (Fixing that threshold also fixes the heap's trim threshold at its default, 128 KiB:
  // every frame's images and clouds were handed back to the system and faulted in again.)
  constexpr int kTrimThresholdBytes = 64 << 20;
  mallopt(M_TRIM_THRESHOLD, kTrimThresholdBytes);
#endif
}

}  // namespace touchtrack
