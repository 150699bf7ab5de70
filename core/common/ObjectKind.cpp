#include "common/ObjectKind.h"

namespace lasergrasp::core {

namespace {
constexpr std::array<const char*, 8> kNames = {"banana", "orange", "ball", "toy",
                                               "mouse",  "cup",    "fork", "spoon"};
}

std::string kindName(ObjectKind kind) {
    return kNames.at(static_cast<std::size_t>(kind));
}

std::optional<ObjectKind> kindFromName(std::string_view name) {
    for (std::size_t i = 0; i < kNames.size(); ++i) {
        if (name == kNames[i]) return static_cast<ObjectKind>(i);
    }
    return std::nullopt;
}

}  // namespace lasergrasp::core
