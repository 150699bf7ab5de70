#include "params/ParameterTable.h"

#include <climits>
#include <cmath>
#include <cstdint>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/AtomicFile.h"
#include "common/InputLimits.h"
#include "common/JsonInput.h"
#include "common/WholeFile.h"

namespace lasergrasp::core {

namespace {

constexpr int kSchemaVersion = 1;

ParameterSpec boolParam(std::string key, bool def, std::string doc) {
    return {std::move(key), ParameterType::Bool, def, "", 0, 1, std::move(doc), {}};
}
ParameterSpec intParam(std::string key, int def, std::string unit, int lo, int hi,
                       std::string doc) {
    return {std::move(key), ParameterType::Int, def, std::move(unit), double(lo),
            double(hi),     std::move(doc),     {}};
}
ParameterSpec doubleParam(std::string key, double def, std::string unit, double lo, double hi,
                          std::string doc) {
    return {
        std::move(key), ParameterType::Double, def, std::move(unit), lo, hi, std::move(doc), {}};
}
ParameterSpec textParam(std::string key, std::string def, std::string doc) {
    return {std::move(key), ParameterType::Text, std::move(def), "", 0, 0, std::move(doc), {}};
}
ParameterSpec choiceParam(std::string key, std::string def, std::vector<std::string> choices,
                          std::string doc) {
    return {std::move(key), ParameterType::Choice, std::move(def), "", 0, 0,
            std::move(doc), std::move(choices)};
}

std::vector<ParameterSpec> makeTable() {
    return {
#define LASERGRASP_BOOL(id, key, def, doc) boolParam(key, def, doc),
#define LASERGRASP_INT(id, key, def, unit, lo, hi, doc) intParam(key, def, unit, lo, hi, doc),
#define LASERGRASP_DOUBLE(id, key, def, unit, lo, hi, doc) doubleParam(key, def, unit, lo, hi, doc),
#define LASERGRASP_TEXT(id, key, def, doc) textParam(key, def, doc),
#define LASERGRASP_CHOICE(id, key, def, doc, ...) choiceParam(key, def, {__VA_ARGS__}, doc),
#include "params/Parameters.def"
#undef LASERGRASP_BOOL
#undef LASERGRASP_INT
#undef LASERGRASP_DOUBLE
#undef LASERGRASP_TEXT
#undef LASERGRASP_CHOICE
    };
}

bool sameType(const ParameterSpec& spec, const ParameterValue& v) {
    switch (spec.type) {
        case ParameterType::Bool:
            return std::holds_alternative<bool>(v);
        case ParameterType::Int:
            return std::holds_alternative<int>(v);
        case ParameterType::Double:
            return std::holds_alternative<double>(v) || std::holds_alternative<int>(v);
        case ParameterType::Choice:
        case ParameterType::Text:
            return std::holds_alternative<std::string>(v);
    }
    return false;
}

const char* typeName(ParameterType type) {
    switch (type) {
        case ParameterType::Bool:
            return "a boolean";
        case ParameterType::Int:
            return "an integer";
        case ParameterType::Double:
            return "a number";
        case ParameterType::Choice:
        case ParameterType::Text:
            return "a string";
    }
    return "?";
}

/// Checks type and range; returns the normalised value or throws with a message naming the key.
ParameterValue checked(const ParameterSpec& spec, const ParameterValue& v) {
    if (!sameType(spec, v)) {
        throw ParameterError(spec.key + ": expected " + typeName(spec.type) + ", got " +
                             toString(v));
    }
    if (spec.type == ParameterType::Double) {
        const double d = std::holds_alternative<int>(v) ? std::get<int>(v) : std::get<double>(v);
        if (!std::isfinite(d) || d < spec.min || d > spec.max) {
            throw ParameterError(spec.key + ": " + toString(d) + " is outside [" +
                                 toString(spec.min) + ", " + toString(spec.max) + "] " + spec.unit);
        }
        return d;
    }
    if (spec.type == ParameterType::Int) {
        const int i = std::get<int>(v);
        if (i < spec.min || i > spec.max) {
            throw ParameterError(spec.key + ": " + std::to_string(i) + " is outside [" +
                                 toString(spec.min) + ", " + toString(spec.max) + "] " + spec.unit);
        }
    }
    if (spec.type == ParameterType::Choice) {
        const auto& s = std::get<std::string>(v);
        bool allowed = false;
        std::string list;
        for (const auto& c : spec.choices) {
            allowed = allowed || c == s;
            list += (list.empty() ? "" : ", ") + c;
        }
        if (!allowed) throw ParameterError(spec.key + ": '" + s + "' is not one of " + list);
    }
    return v;
}

std::size_t indexOf(const std::string& key) {
    const auto& table = parameterTable();
    for (std::size_t i = 0; i < table.size(); ++i) {
        if (table[i].key == key) return i;
    }
    throw ParameterError("unknown parameter '" + key + "'");
}

ParameterValue fromJsonValue(const std::string& key, const nlohmann::json& j) {
    if (j.is_boolean()) return j.get<bool>();
    if (j.is_number_integer()) {
        // nlohmann converts by a cast, which would run 4294967303 as 7.
        const bool fits = j.is_number_unsigned() ? j.get<std::uint64_t>() <= std::uint64_t(INT_MAX)
                                                 : j.get<std::int64_t>() >= INT_MIN &&
                                                       j.get<std::int64_t>() <= INT_MAX;
        if (!fits) throw ParameterError(key + ": " + j.dump() + " does not fit an integer");
        return j.get<int>();
    }
    if (j.is_number_float()) return j.get<double>();
    if (j.is_string()) return j.get<std::string>();
    // The type only (see fromJson).
    throw ParameterError(key + ": unsupported JSON value (" + j.type_name() + ")");
}

}  // namespace

const std::vector<ParameterSpec>& parameterTable() {
    static const std::vector<ParameterSpec> table = makeTable();
    return table;
}

const ParameterSpec& parameterSpec(const std::string& key) {
    return parameterTable()[indexOf(key)];
}

std::string toString(const ParameterValue& value) {
    return std::visit(
        [](const auto& v) -> std::string {
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, bool>) {
                return v ? "true" : "false";
            } else if constexpr (std::is_same_v<T, std::string>) {
                return v;
            } else {
                std::ostringstream out;
                out << v;
                return out.str();
            }
        },
        value);
}

ParameterSet::ParameterSet() {
    for (const auto& spec : parameterTable()) values_.push_back(spec.defaultValue);
}

const ParameterValue& ParameterSet::get(const std::string& key) const {
    return values_[indexOf(key)];
}

bool ParameterSet::getBool(const std::string& key) const {
    return std::get<bool>(get(key));
}
int ParameterSet::getInt(const std::string& key) const {
    return std::get<int>(get(key));
}
double ParameterSet::getDouble(const std::string& key) const {
    return std::get<double>(get(key));
}
std::string ParameterSet::getChoice(const std::string& key) const {
    return std::get<std::string>(get(key));
}

void ParameterSet::set(const std::string& key, const ParameterValue& value) {
    const std::size_t i = indexOf(key);
    values_[i] = checked(parameterTable()[i], value);
}

std::string ParameterSet::toJson() const {
    nlohmann::json params = nlohmann::json::object();
    const auto& table = parameterTable();
    for (std::size_t i = 0; i < table.size(); ++i) {
        std::visit([&](const auto& v) { params[table[i].key] = v; }, values_[i]);
    }
    return nlohmann::json{{"schema", kSchemaVersion}, {"parameters", params}}.dump(2);
}

ParameterSet ParameterSet::fromJson(const std::string& text) {
    nlohmann::json root;
    try {
        root = parseJsonWithin<nlohmann::json>(text);
    } catch (const JsonInputError& e) {  // a syntax error, a number overflow, too deep
        throw ParameterError(std::string("not valid JSON: ") + e.what());
    }
    if (!root.is_object() || !root.contains("parameters") || !root["parameters"].is_object()) {
        throw ParameterError("expected an object with a \"parameters\" object");
    }
    const auto schema = root.find("schema");
    if (schema == root.end() || !schema->is_number_integer() ||
        schema->get<std::int64_t>() != kSchemaVersion) {
        const std::string found = schema == root.end()     ? std::string("none")
                                  : schema->is_primitive() ? schema->dump()
                                                           : std::string(schema->type_name());
        throw ParameterError("unsupported schema version " + found + " (this build reads " +
                             std::to_string(kSchemaVersion) + ")");
    }
    ParameterSet result;
    std::string problems;
    for (const auto& [key, value] : root["parameters"].items()) {
        try {
            result.set(key, fromJsonValue(key, value));
        } catch (const ParameterError& e) {
            problems += std::string(problems.empty() ? "" : "; ") + e.what();
        }
    }
    if (!problems.empty()) throw ParameterError(problems);
    return result;
}

ParameterSet ParameterSet::load(const std::string& path) {
    std::string text;
    try {
        text = readWholeFile(path);
    } catch (const WholeFileError& e) {
        throw ParameterError(path + ": cannot open the file (" + e.what() + ")");
    }
    try {
        return fromJson(text);
    } catch (const ParameterError& e) {
        throw ParameterError(path + ": " + e.what());
    }
}

void ParameterSet::save(const std::string& path) const {
    try {
        writeFileAtomically(path, toJson() + '\n');
    } catch (const std::runtime_error& e) {
        throw ParameterError(e.what());
    }
}

bool changedUnder(const std::string& prefix, const ParameterSet& a, const ParameterSet& b) {
    for (const auto& spec : parameterTable()) {
        if (spec.key.rfind(prefix, 0) == 0 && a.get(spec.key) != b.get(spec.key)) return true;
    }
    return false;
}

}  // namespace lasergrasp::core
