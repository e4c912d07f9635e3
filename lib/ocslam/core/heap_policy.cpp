#include "ocslam/core/heap_policy.h"

#include <cstdlib>  // defines __GLIBC__ with glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace ocslam::core {

void retainFreedMemory() {
#if defined(__GLIBC__)
  // Fixed thresholds also switch off glibc's dynamic adjustment of both. 32 MiB is the largest
  // mmap threshold mallopt accepts on 64-bit glibc (larger blocks are still mapped).
  constexpr int kLargestMmapThresholdBytes = 32 << 20;  // 32 MiB
  mallopt(M_MMAP_THRESHOLD, kLargestMmapThresholdBytes);
  mallopt(M_TRIM_THRESHOLD, -1);  // -1: the heap's top is never given back
#endif
}

}  // namespace ocslam::core
