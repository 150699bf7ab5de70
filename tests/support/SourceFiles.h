#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include "io/OpenSource.h"
#include "io/SourceError.h"
#include "support/TestData.h"

namespace lasergrasp::test {

/// Why opening `uri` fails (the SourceError's message), or "" when it opens.
inline std::string openError(const std::string& uri) {
    try {
        core::openSource(core::SourceUri::parse(uri), {});
    } catch (const core::SourceError& e) {
        return e.what();
    }
    return "";
}

/// Writes `dir` as a TUM folder of `frames` copies of the real TUM frame of ../shared/data,
/// 1/30 s apart, each depth image 5 ms after its colour image, with `intrinsicsJson` as its
/// intrinsics.json unless empty. Returns the folder.
inline std::string writeRealTumFolder(const std::filesystem::path& dir, int frames,
                                      const std::string& intrinsicsJson) {
    namespace fs = std::filesystem;
    fs::create_directories(dir / "rgb");
    fs::create_directories(dir / "depth");
    std::ofstream rgb(dir / "rgb.txt"), depth(dir / "depth.txt");
    rgb << "# color images\n";
    depth << "# depth maps\n";
    for (int i = 0; i < frames; ++i) {
        const std::string t = std::to_string(100.0 + i / 30.0);
        const std::string td = std::to_string(100.005 + i / 30.0);
        fs::copy_file(sharedDataPath("tum-frame/color.png"), dir / ("rgb/" + t + ".png"));
        fs::copy_file(sharedDataPath("tum-frame/depth.png"), dir / ("depth/" + td + ".png"));
        rgb << t << " rgb/" << t << ".png\n";
        depth << td << " depth/" << td << ".png\n";
    }
    if (!intrinsicsJson.empty()) std::ofstream(dir / "intrinsics.json") << intrinsicsJson;
    return dir.string();
}

}  // namespace lasergrasp::test
