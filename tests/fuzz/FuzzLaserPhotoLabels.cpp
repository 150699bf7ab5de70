// The laser photo labels CSV of eval-laser-photos: readLaserPhotos(), with a data root holding
// the photo the seeds name (laser/green-spot.png, an empty file: only its existence is read).
#include <fstream>

#include "FuzzSupport.h"
#include "eval/LaserPhotoEvaluation.h"

namespace {

/// The data root, made once with the seeds' photo.
const std::filesystem::path& dataRoot() {
    static const std::filesystem::path root = [] {
        const std::filesystem::path dir = lasergrasp::fuzz::scratchFolder() / "data";
        std::filesystem::create_directories(dir / "laser");
        std::ofstream(dir / "laser" / "green-spot.png");
        return dir;
    }();
    return root;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::filesystem::path& root = dataRoot();
    const std::string path = lasergrasp::fuzz::writeScratchFile("labels.csv", data, size);
    try {
        lasergrasp::core::readLaserPhotos(path, root);
    } catch (const std::runtime_error&) {  // the error readLaserPhotos() documents
    }
    return 0;
}
