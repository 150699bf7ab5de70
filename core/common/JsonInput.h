#pragma once

#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "common/InputLimits.h"

namespace lasergrasp::core {

/// JSON text that cannot be taken: a syntax error, a number out of range, or nesting deeper than
/// the limit; what() is the problem without the file name, so that each loader adds its own.
class JsonInputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// `text` parsed as JSON (Json: nlohmann::json or ordered_json), refused when it nests deeper
/// than `maxDepth` levels. The depth is checked by the parser's callback as each level opens,
/// so a file nested 80 000 levels deep is refused before its deep part is built; every later
/// copy, dump or destruction of an accepted value then recurses at most `maxDepth` levels.
template <typename Json>
Json parseJsonWithin(const std::string& text, int maxDepth = inputLimits().jsonDepth) {
    struct TooDeep {};
    using Event = typename Json::parse_event_t;
    // `depth` counts the containers already open: 0 for the outermost one.
    const auto check = [maxDepth](int depth, Event event, Json&) {
        const bool opens = event == Event::object_start || event == Event::array_start;
        if (opens && depth >= maxDepth) throw TooDeep{};
        return true;
    };
    try {
        return Json::parse(text, check);
    } catch (const TooDeep&) {
        throw JsonInputError("nested more than " + std::to_string(maxDepth) +
                             " levels deep (io.limits.json_depth)");
    } catch (const typename Json::exception& e) {
        throw JsonInputError(e.what());
    }
}

}  // namespace lasergrasp::core
