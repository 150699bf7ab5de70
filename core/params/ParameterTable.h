#pragma once

#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "params/ParameterKeys.h"

namespace lasergrasp::core {

/// The kind of value a parameter holds.
enum class ParameterType { Bool, Int, Double, Choice, Text };

/// A parameter's value: bool, int, double, or the string of a Choice or Text (e.g. a file path).
using ParameterValue = std::variant<bool, int, double, std::string>;

/// One row of the parameter table: everything the GUI, JSON and validation need to know.
struct ParameterSpec {
    std::string key;  ///< "stage.name", e.g. "sim.noise.sigma_z0_mm"
    ParameterType type = ParameterType::Double;
    ParameterValue defaultValue;
    std::string unit;  ///< "mm", "px", "Hz", "" for unitless
    double min = 0.0;  ///< inclusive range for Int and Double
    double max = 0.0;
    std::string doc;                   ///< one line: what it does
    std::vector<std::string> choices;  ///< allowed values of a Choice
};

/// The one declarative table of every tunable value of every stage.
const std::vector<ParameterSpec>& parameterTable();

/// The row for a key; throws ParameterError for an unknown key.
const ParameterSpec& parameterSpec(const std::string& key);

/// A rejected parameter file or value; what() says which key and why.
class ParameterError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A complete, validated set of values for the table (starts at the defaults).
class ParameterSet {
public:
    ParameterSet();

    bool getBool(const std::string& key) const;
    int getInt(const std::string& key) const;
    double getDouble(const std::string& key) const;
    std::string getChoice(const std::string& key) const;
    std::string getText(const std::string& key) const { return getChoice(key); }
    const ParameterValue& get(const std::string& key) const;

    /// The value of a typed key (param::...): its name and type are checked when compiling.
    bool get(ParameterKey<bool> key) const { return getBool(key.name); }
    int get(ParameterKey<int> key) const { return getInt(key.name); }
    double get(ParameterKey<double> key) const { return getDouble(key.name); }
    std::string get(ParameterKey<std::string> key) const { return getChoice(key.name); }
    /// Sets the value of a typed key, checking its range (ParameterError otherwise).
    template <typename T>
    void set(ParameterKey<T> key, const typename ParameterKey<T>::Value& value) {
        set(std::string(key.name), ParameterValue(value));
    }

    /// Sets a value after checking its key, type and range; throws ParameterError otherwise.
    /// An int is accepted for a Double parameter.
    void set(const std::string& key, const ParameterValue& value);

    /// JSON object {"schema": 1, "parameters": {key: value}}; missing keys keep defaults.
    std::string toJson() const;
    /// Parses and validates; throws ParameterError listing every problem found.
    static ParameterSet fromJson(const std::string& text);
    /// Reads a JSON file; throws ParameterError naming the file.
    static ParameterSet load(const std::string& path);
    /// Writes a JSON file atomically (temporary file, then rename); throws ParameterError.
    void save(const std::string& path) const;

    bool operator==(const ParameterSet& other) const { return values_ == other.values_; }

private:
    std::vector<ParameterValue> values_;  ///< parallel to parameterTable()
};

/// Human-readable form of a value ("true", "3", "0.5", "mouse").
std::string toString(const ParameterValue& value);

/// Whether any parameter whose key starts with `prefix` ("vision.lock.") differs between a and b.
bool changedUnder(const std::string& prefix, const ParameterSet& a, const ParameterSet& b);

}  // namespace lasergrasp::core
