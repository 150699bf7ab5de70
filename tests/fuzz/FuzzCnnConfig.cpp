// The detector model description: loadCnnModelConfig(), as the pipeline calls it for a .json.
#include "FuzzSupport.h"
#include "vision/CnnModelConfig.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = lasergrasp::fuzz::writeScratchFile("model.json", data, size);
    try {
        lasergrasp::core::loadCnnModelConfig(path, lasergrasp::fuzz::scratchFolder().string());
    } catch (const lasergrasp::core::CnnModelError&) {  // the one error it documents
    }
    return 0;
}
