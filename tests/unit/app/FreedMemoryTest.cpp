#include <sys/resource.h>

#include <cstring>
#include <memory>

#include <gtest/gtest.h>

#include "FreedMemory.h"

namespace {

/// Page faults of this process so far.
long minorFaults() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_minflt;
}

/// Page faults of allocating, filling and freeing a block of `bytes` (a frame's cloud).
long faultsOfABlock(std::size_t bytes) {
    const long before = minorFaults();
    auto block = std::make_unique<char[]>(bytes);
    std::memset(block.get(), 1, bytes);
    block.reset();
    return minorFaults() - before;
}

}  // namespace

TEST(FreedMemory, AFreedFrameBufferIsReusedWithoutFaultingItsPagesAgain) {
    constexpr std::size_t kBlock = 4 << 20;  // 1024 pages of 4 KiB
#ifdef __SANITIZE_ADDRESS__
    GTEST_SKIP() << "AddressSanitizer replaces glibc's malloc, whose thresholds this tunes";
#endif
    ASSERT_TRUE(lasergrasp::app::keepFreedMemoryInProcess());
    faultsOfABlock(kBlock);  // the first time, the heap grows and its pages come in
    // glibc's default would map this block fresh and give it back every time: 1024 faults.
    EXPECT_LT(faultsOfABlock(kBlock), 64);
    EXPECT_LT(faultsOfABlock(kBlock), 64);
}
