#include "common/InputLimits.h"

#include <mutex>

namespace lasergrasp::core {

namespace {

std::mutex limitsMutex;
InputLimits limitsInForce;

}  // namespace

InputLimits inputLimits() {
    const std::lock_guard<std::mutex> lock(limitsMutex);
    return limitsInForce;
}

void setInputLimits(const InputLimits& limits) {
    const std::lock_guard<std::mutex> lock(limitsMutex);
    limitsInForce = limits;
}

}  // namespace lasergrasp::core
