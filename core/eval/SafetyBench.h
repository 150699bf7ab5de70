#pragma once

#include <cstdint>
#include <string>

#include "params/ParameterTable.h"

namespace lasergrasp::core {

/// How long and how often `lasergrasp-cli safety-bench` measures.
struct SafetyBenchOptions {
    int estopTries = 100;       ///< E-stops, each during a long stage
    int watchdogTries = 10;     ///< trips of each watchdog
    int sessionCommands = 400;  ///< random commands of the unchecked-commands session
    double longStageS = 1.0;    ///< the stage running while the E-stop is pressed
    std::uint64_t seed = 1;
    ParameterSet params;
};

/// `lasergrasp-cli safety-bench`: the E-stop's latency (from the call to the driver's halted
/// state) while a long stage runs on the worker, each wall-clock watchdog's halt time from the
/// moment its signal went silent, both through the real Worker, Pipeline, GraspStage and
/// GraspExecution with the simulated arm; and a random session of jogs, joint and pose moves
/// whose every executed control step an independent SafetyEnvelope judges:
/// unchecked_commands_sent counts the accepted commands that left the envelope. JSON.
std::string runSafetyBench(const SafetyBenchOptions& options);

}  // namespace lasergrasp::core
