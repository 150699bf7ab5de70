// A template library's metadata.json: loadTemplateLibrary() on a folder that holds the input as
// metadata.json and one valid view cloud, view_0.pcd (the seeds name it), so that metadata
// passing validation goes on to the cloud reader.
#include <fstream>

#include "FuzzSupport.h"
#include "pose/TemplateLibrary.h"

namespace {

/// Three points with x, y, z and rgb, as saveTemplateLibrary() writes a view (in ASCII).
constexpr char kViewCloud[] =
    "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\n"
    "WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n"
    "0 0 0.5 255\n0.01 0 0.5 255\n0 0.01 0.5 255\n";

/// The library folder, made once with its view cloud.
std::string libraryFolder() {
    static const std::string folder = [] {
        const std::filesystem::path dir = lasergrasp::fuzz::scratchFolder() / "library";
        std::filesystem::create_directory(dir);
        std::ofstream(dir / "view_0.pcd") << kViewCloud;
        return dir.string();
    }();
    return folder;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string folder = libraryFolder();
    lasergrasp::fuzz::writeScratchFile("library/metadata.json", data, size);
    try {
        lasergrasp::core::loadTemplateLibrary(folder);
    } catch (const lasergrasp::core::TemplateLibraryError&) {  // the one error it documents
    }
    return 0;
}
