#pragma once

namespace lasergrasp::app {

/// Makes the C library keep the memory a frame frees for the next frame, instead of giving it
/// back to the kernel. Call once at the start of main(), before any thread starts.
///
/// Why: glibc serves a block above its mmap threshold (128 KiB at first, then the largest block
/// freed) with fresh pages and returns them to the kernel on free(), and trims the heap's top
/// beyond twice that. Every frame allocates clouds and images of 1-3 MB, so each frame faulted
/// its pages in anew: on this project's 2-core machines a page fault costs about 8 us, a 2.4 MB
/// cloud copy 5 ms instead of 0.05 ms, and the live loop lost more than a third of its time to it. The
/// resident size then stays at the largest a frame needed, which the memory goal of the live
/// loop wants flat anyway.
bool keepFreedMemoryInProcess();

}  // namespace lasergrasp::app
