// The scene JSON: loadScene(), which the CLI and the GUI reach through loadSceneOrDemo().
#include "FuzzSupport.h"
#include "sim/SceneLoader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = lasergrasp::fuzz::writeScratchFile("scene.json", data, size);
    try {
        lasergrasp::core::loadScene(path);
    } catch (const lasergrasp::core::SceneError&) {  // the one error loadScene() documents
    }
    return 0;
}
