#include "core/common/allocator_tuning.h"

#include <cstdlib>  // defines __GLIBC__ (through <features.h>) with glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace aerosens {

void TuneAllocatorForRepeatedRuns() {
#if defined(__GLIBC__)
  constexpr int kMmapThresholdBytes = 32 << 20;  // glibc's maximum for 64-bit
  constexpr int kTrimThresholdBytes = 256 << 20;
  mallopt(M_MMAP_THRESHOLD, kMmapThresholdBytes);
  mallopt(M_TRIM_THRESHOLD, kTrimThresholdBytes);
#endif
}

}  // namespace aerosens
