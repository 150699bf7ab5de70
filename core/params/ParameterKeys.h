#pragma once

#include <string>

namespace lasergrasp::core {

/// A parameter's key with the type of its value, made from the table (params/Parameters.def),
/// so that a misspelt key or a wrong type is a compile error rather than a ParameterError.
template <typename T>
struct ParameterKey {
    using Value = T;
    const char* name;
};

/// One typed key per row of the table: param::vision_laser_min_confidence is
/// "vision.laser.min_confidence" (dots become underscores).
namespace param {
#define LASERGRASP_BOOL(id, key, ...) inline constexpr ParameterKey<bool> id{key};
#define LASERGRASP_INT(id, key, ...) inline constexpr ParameterKey<int> id{key};
#define LASERGRASP_DOUBLE(id, key, ...) inline constexpr ParameterKey<double> id{key};
#define LASERGRASP_TEXT(id, key, ...) inline constexpr ParameterKey<std::string> id{key};
#define LASERGRASP_CHOICE(id, key, ...) inline constexpr ParameterKey<std::string> id{key};
#include "params/Parameters.def"
#undef LASERGRASP_BOOL
#undef LASERGRASP_INT
#undef LASERGRASP_DOUBLE
#undef LASERGRASP_TEXT
#undef LASERGRASP_CHOICE
}  // namespace param

}  // namespace lasergrasp::core
