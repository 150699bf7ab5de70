#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/ObjectKind.h"

namespace lasergrasp::core {

/// What each class of a model (by class index) becomes: one of the 8 object kinds, the laser
/// dot, or nothing (ignored, like COCO's "person").
class CnnClassMap {
public:
    /// Checks that every key of `map` is one of `names` and every target a kind name or "laser";
    /// throws CnnModelError starting with `origin` (the file the map came from) otherwise.
    CnnClassMap(std::vector<std::string> names, const std::map<std::string, std::string>& map,
                const std::string& origin);

    /// The class names of the model, one per class index.
    const std::vector<std::string>& names() const { return names_; }
    /// Number of classes of the model.
    int classCount() const { return static_cast<int>(names_.size()); }
    /// Whether the class maps to nothing and its boxes are dropped.
    bool ignored(int classId) const { return !laser(classId) && !kind(classId).has_value(); }
    /// Whether the class is the laser dot.
    bool laser(int classId) const { return targets_.at(classId).laser; }
    /// The object kind of the class, if it maps to one.
    std::optional<ObjectKind> kind(int classId) const { return targets_.at(classId).kind; }
    /// Whether any class maps to the laser dot.
    bool hasLaser() const;

private:
    struct Target {
        bool laser = false;
        std::optional<ObjectKind> kind;
    };
    std::vector<std::string> names_;
    std::vector<Target> targets_;  ///< parallel to names_
};

/// Reads a class-names file (one name per line, trailing blank lines allowed); throws
/// CnnModelError naming the file when it is missing, empty or has a blank line inside.
std::vector<std::string> readClassNames(const std::string& path);

}  // namespace lasergrasp::core
