#pragma once

#include <string>

namespace lasergrasp::core {

/// A JSON value as an error message shows it: a number, string, bool or null as written, an
/// array or object by its type only, since dump() recurses and a value read from a file may be
/// nested 80 000 levels deep (a stack overflow). Json: nlohmann::json or ordered_json.
template <typename Json>
std::string jsonValueForMessage(const Json& value) {
    return value.is_primitive() ? value.dump() : "an " + std::string(value.type_name());
}

}  // namespace lasergrasp::core
