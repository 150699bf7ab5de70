#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "params/ParameterTable.h"

namespace lasergrasp::cli {

/// How a command reads its frames: `--source URI` (see `lasergrasp-cli --help-sources`),
/// paced or not, looped or not.
struct SourceArgs {
    std::string uri;
    bool realtime = false;
    bool loop = false;
};

/// Adds --source, --realtime and --loop to `cmd`.
void addSourceOptions(CLI::App& cmd, SourceArgs& args);

/// `run`: the pipeline on the source through the Worker; recordings played as fast as taken go
/// in lockstep (every frame processed).
int runOnSource(const SourceArgs& source, const core::ParameterSet& params, std::uint64_t frames,
                const std::string& jsonPath);
/// `record`: a TUM folder with session.json and events.jsonl (and truth/ for the simulation).
int recordCommand(const SourceArgs& source, const core::ParameterSet& params,
                  const std::string& out, std::uint64_t frames, const std::string& jsonPath);
/// `devices`: the OpenNI2 cameras connected.
int devicesCommand(const std::string& jsonPath);
/// `eval-detection --source --labels`: laser figures on labelled footage, in sequence.
int evalFootageCommand(const SourceArgs& source, const core::ParameterSet& params,
                       const std::string& labelsPath, const std::string& jsonPath);
/// `detect-laser --source`: the laser detection of every frame, in sequence, as JSON lines.
int detectLaserOnSource(const SourceArgs& source, const core::ParameterSet& params,
                        const std::string& jsonPath);

/// `capture-templates --source`: a guided capture of the object of `kind` (the largest on the
/// table, or the one whose box holds pixel `at`) while a caregiver turns it; writes the library
/// to `out`. Fails, saving nothing, when the source ends before all views are taken.
int guidedCaptureCommand(const SourceArgs& source, const core::ParameterSet& params,
                         const std::string& kind, int k, const std::vector<int>& at,
                         const std::string& out, const std::string& jsonPath);

}  // namespace lasergrasp::cli
