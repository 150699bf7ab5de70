#pragma once

#include <memory>
#include <string>

#include "io/OpenSource.h"
#include "params/ParameterTable.h"
#include "sensor/FrameSource.h"

namespace lasergrasp::core {
class SimulatedSource;
}

namespace lasergrasp::app {

/// A source as both executables open it from `--source URI`.
struct OpenedSource {
    std::unique_ptr<core::FrameSource> source;
    /// The simulation inside `source` when the URI is `sim:` (laser aim, arm, turntable).
    core::SimulatedSource* simulation = nullptr;
    /// Something the user should know that did not stop it (a scene that fell back to the demo).
    std::string warning;
};

/// Opens `uri`: `sim:demo` or `sim:SCENE.json` builds the simulation (paced when
/// playback.speed > 0), every other scheme opens through io (openSource). Throws
/// core::SourceError or core::SceneError with a message naming what is wrong.
OpenedSource openNamedSource(const std::string& uri, const core::ParameterSet& params,
                             const core::PlaybackOptions& playback);

}  // namespace lasergrasp::app
