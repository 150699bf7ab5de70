#include "vision/CnnClassMap.h"

#include <algorithm>
#include <sstream>

#include "common/WholeFile.h"
#include "vision/CnnModelConfig.h"

namespace lasergrasp::core {

CnnClassMap::CnnClassMap(std::vector<std::string> names,
                         const std::map<std::string, std::string>& map, const std::string& origin)
    : names_(std::move(names)), targets_(names_.size()) {
    for (const auto& [modelClass, target] : map) {
        const auto it = std::find(names_.begin(), names_.end(), modelClass);
        if (it == names_.end()) {
            throw CnnModelError(origin + ": the class map names \"" + modelClass +
                                "\", which is not a class of the model");
        }
        Target& t = targets_[static_cast<std::size_t>(it - names_.begin())];
        if (target == kCnnLaserTarget) {
            t.laser = true;
        } else if (const auto kind = kindFromName(target)) {
            t.kind = kind;
        } else {
            std::string allowed;
            for (const ObjectKind k : kAllObjectKinds) allowed += kindName(k) + ", ";
            throw CnnModelError(origin + ": class map target \"" + target + "\" (for \"" +
                                modelClass + "\") is not one of " + allowed + kCnnLaserTarget);
        }
    }
}

bool CnnClassMap::hasLaser() const {
    return std::any_of(targets_.begin(), targets_.end(), [](const Target& t) { return t.laser; });
}

std::vector<std::string> readClassNames(const std::string& path) {
    std::istringstream in;
    try {
        in.str(readWholeFile(path));
    } catch (const WholeFileError& e) {
        throw CnnModelError(path + ": cannot open the class names file: " + e.what());
    }
    std::vector<std::string> names;
    std::string line;
    while (std::getline(in, line)) {
        // Names files written on Windows end their lines in \r; a name never does.
        while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
        names.push_back(line);
    }
    while (!names.empty() && names.back().empty()) names.pop_back();
    if (names.empty()) throw CnnModelError(path + ": the class names file is empty");
    const auto blank = std::find(names.begin(), names.end(), std::string());
    if (blank != names.end()) {
        throw CnnModelError(path + ": line " + std::to_string(blank - names.begin() + 1) +
                            " is blank (one class name per line, in class order)");
    }
    return names;
}

}  // namespace lasergrasp::core
