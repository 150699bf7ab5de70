#pragma once

#include <string>

namespace lasergrasp::core {

/// Time one pipeline stage took on one frame.
struct StageTiming {
    std::string stage;
    double ms = 0.0;
};

}  // namespace lasergrasp::core
