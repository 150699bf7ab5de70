#pragma once

#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace lasergrasp::core {

/// Threads a pose stage may use: the machine has two cores. The pipeline waits for the pose
/// while it runs, so its threads do not compete with another stage of the same frame.
constexpr int kPoseThreads = 2;

/// f(0), ..., f(n - 1) on up to kPoseThreads threads (the caller's among them), returned in
/// index order whatever the threads' timing: the same results as one thread. For independent
/// refinements of one estimate (ICP seeds, basins, visibility placements). `f` must not throw.
/// std::thread, not OpenMP: compiled with -fopenmp, the FLANN searches instantiated in the pose
/// code open an OpenMP region per query, which made single-point searches 4-8 times slower.
template <typename F>
auto inParallel(std::size_t n, F&& f) {
    std::vector<decltype(f(std::size_t(0)))> results(n);
    std::atomic<std::size_t> next{0};
    const auto work = [&] {
        for (std::size_t i = next++; i < n; i = next++) results[i] = f(i);
    };
    std::vector<std::thread> helpers;
    for (std::size_t t = 1; t < std::size_t(kPoseThreads) && t < n; ++t) helpers.emplace_back(work);
    work();
    for (auto& h : helpers) h.join();
    return results;
}

}  // namespace lasergrasp::core
