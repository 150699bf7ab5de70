#pragma once

#include <chrono>
#include <string>
#include <vector>

namespace lasergrasp::core {

/// Time one pipeline stage took on one frame.
struct StageTiming {
    std::string stage;
    double ms = 0.0;
};

/// Runs `f`, appends the time it took to `timings` under `stage`, and returns what `f` returned.
template <typename F>
auto timeStage(std::vector<StageTiming>& timings, const char* stage, F&& f) {
    const auto start = std::chrono::steady_clock::now();
    struct Record {  // records on every exit, so a void `f` works too
        std::vector<StageTiming>& timings;
        const char* stage;
        std::chrono::steady_clock::time_point start;
        ~Record() {
            timings.push_back({stage, std::chrono::duration<double, std::milli>(
                                          std::chrono::steady_clock::now() - start)
                                          .count()});
        }
    } record{timings, stage, start};
    return f();
}

}  // namespace lasergrasp::core
