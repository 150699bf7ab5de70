#pragma once

#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace lasergrasp::core {

/// Threads one stage may use for its independent parts: the machine has two cores, and the
/// processing thread waits for the stage meanwhile, so no other stage of the frame competes.
constexpr int kStageThreads = 2;

/// f(0), ..., f(n - 1) on up to kStageThreads threads (the caller's among them), returned in
/// index order whatever the threads' timing: the same results as one thread. For independent
/// parts of one stage (a segmentation's clusters, a pose estimate's ICP seeds and basins). An
/// exception from `f` is rethrown here once every thread has stopped (the first one thrown).
/// std::thread, not OpenMP: compiled with -fopenmp, the FLANN searches instantiated in the
/// project's code open an OpenMP region per query, which made single-point searches 4-8 times
/// slower.
template <typename F>
auto inParallel(std::size_t n, F&& f) {
    std::vector<decltype(f(std::size_t(0)))> results(n);
    std::atomic<std::size_t> next{0};
    std::mutex failure;
    std::exception_ptr error;
    const auto work = [&] {
        for (std::size_t i = next++; i < n; i = next++) {
            try {
                results[i] = f(i);
            } catch (...) {
                const std::lock_guard<std::mutex> lock(failure);
                if (!error) error = std::current_exception();
                next = n;  // the others stop at their next index
            }
        }
    };
    std::vector<std::thread> helpers;
    for (std::size_t t = 1; t < std::size_t(kStageThreads) && t < n; ++t)
        helpers.emplace_back(work);
    work();
    for (auto& h : helpers) h.join();
    if (error) std::rethrow_exception(error);
    return results;
}

/// a() on the caller's thread and b() on one helper: two independent parts of one stage that
/// return different things (a segmentation's cluster search and its low-region map). An
/// exception from either is rethrown here once both have stopped, a()'s first.
template <typename A, typename B>
void concurrently(A&& a, B&& b) {
    std::exception_ptr helperError;
    std::thread helper([&] {
        try {
            b();
        } catch (...) {
            helperError = std::current_exception();
        }
    });
    std::exception_ptr callerError;
    try {
        a();
    } catch (...) {
        callerError = std::current_exception();
    }
    helper.join();
    if (callerError) std::rethrow_exception(callerError);
    if (helperError) std::rethrow_exception(helperError);
}

}  // namespace lasergrasp::core
