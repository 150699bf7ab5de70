#include "FreedMemory.h"

#if __has_include(<malloc.h>)
#include <malloc.h>
#endif

namespace lasergrasp::app {

namespace {

/// Blocks up to this size come from the heap, whose freed memory is reused (a 640x480 frame's
/// largest buffers are a few MB). glibc takes no more than 32 MiB on a 64-bit system.
constexpr int kMmapThresholdBytes = 32 << 20;
/// The heap's free top is given back to the kernel only beyond this.
constexpr int kTrimThresholdBytes = 1 << 30;

}  // namespace

bool keepFreedMemoryInProcess() {
#if defined(M_MMAP_THRESHOLD) && defined(M_TRIM_THRESHOLD)
    // Setting either also stops glibc from moving the thresholds by itself.
    return mallopt(M_MMAP_THRESHOLD, kMmapThresholdBytes) == 1 &&
           mallopt(M_TRIM_THRESHOLD, kTrimThresholdBytes) == 1;
#else
    return false;
#endif
}

}  // namespace lasergrasp::app
