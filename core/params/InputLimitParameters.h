#pragma once

#include "common/InputLimits.h"
#include "params/ParameterTable.h"

namespace lasergrasp::core {

/// The input limits a parameter set gives (io.limits.*).
InputLimits inputLimitsFrom(const ParameterSet& params);

}  // namespace lasergrasp::core
