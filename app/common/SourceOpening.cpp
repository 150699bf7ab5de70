#include "SourceOpening.h"

#include "io/SourceUri.h"
#include "sim/SceneLoader.h"
#include "sim/SimulatedSource.h"

namespace lasergrasp::app {

OpenedSource openNamedSource(const std::string& uri, const core::ParameterSet& params,
                             const core::PlaybackOptions& playback) {
    const core::SourceUri parsed = core::SourceUri::parse(uri);
    OpenedSource opened;
    if (parsed.scheme != "sim") {
        opened.source = core::openSource(parsed, playback);
        return opened;
    }
    core::SceneLoadResult loaded = core::loadSceneOrDemo(parsed.location);
    opened.warning = loaded.warning;
    auto simulation = std::make_unique<core::SimulatedSource>(std::move(loaded.scene), params,
                                                              playback.speed > 0);
    opened.simulation = simulation.get();
    opened.source = std::move(simulation);
    return opened;
}

}  // namespace lasergrasp::app
