#include "vision/LaserWeights.h"

#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>
#include <utility>

#include <nlohmann/json.hpp>

#include "common/JsonInput.h"
#include "common/WholeFile.h"

namespace lasergrasp::core {

namespace {

double weight(const nlohmann::json& set, const char* name, const std::string& where,
              bool optional = false) {
    if (optional && !set.contains(name)) return 0.0;
    if (!set.contains(name) || !set.at(name).is_number()) {
        throw std::runtime_error(where + "." + name + " is missing or not a number");
    }
    const double value = set.at(name).get<double>();
    if (!std::isfinite(value)) throw std::runtime_error(where + "." + name + " is not finite");
    return value;
}

LaserWeights weightsOf(const nlohmann::json& root, const std::string& name) {
    if (!root.contains(name) || !root.at(name).is_object()) {
        throw std::runtime_error("no \"" + name + "\" weights");
    }
    const nlohmann::json& set = root.at(name);
    // A braced list is evaluated in order, so the first bad key is the one reported; "added_*"
    // came later and may be absent in older files (0).
    const LaserFeatures w{
        weight(set, "halo_median", name),      weight(set, "halo_upper", name),
        weight(set, "roundness", name),        weight(set, "saturated_near", name),
        weight(set, "saturated_far", name),    weight(set, "added_known", name, true),
        weight(set, "added_light", name, true)};
    return laserWeightsOf(w, weight(set, "bias", name));
}

LaserWeightSet parse(const std::string& path) {
    std::string text;
    try {
        text = readWholeFile(path);
    } catch (const WholeFileError& e) {
        throw std::runtime_error(path + ": cannot open the laser detector's weights: " + e.what());
    }
    try {
        const nlohmann::json root = parseJsonWithin<nlohmann::json>(text);
        if (!root.is_object() || root.value("schema", 0) != 1) {
            throw std::runtime_error("not a schema 1 weights file");
        }
        LaserWeightSet set;
        for (const LaserCoreKind kind : kLaserCoreKinds) {
            set.of(kind) = weightsOf(root, laserCoreKindName(kind));
        }
        // The provenance's texts only (a flat object of strings): nothing here recurses.
        if (root.contains("provenance") && root.at("provenance").is_object()) {
            for (const auto& [key, value] : root.at("provenance").items()) {
                if (!value.is_string()) continue;
                set.provenance +=
                    (set.provenance.empty() ? "" : "; ") + key + ": " + value.get<std::string>();
            }
        }
        return set;
    } catch (const JsonInputError& e) {
        throw std::runtime_error(path + ": not valid JSON (" + e.what() + ")");
    } catch (const nlohmann::json::exception& e) {
        throw std::runtime_error(path + ": not valid JSON (" + e.what() + ")");
    } catch (const std::runtime_error& e) {
        throw std::runtime_error(path + ": " + e.what());
    }
}

}  // namespace

double laserScore(const LaserWeights& w, const LaserFeatures& f) {
    return w.haloMedian * f[0] + w.haloUpper * f[1] + w.roundness * f[2] + w.saturatedNear * f[3] +
           w.saturatedFar * f[4] + w.addedKnown * f[5] + w.addedLight * f[6] + w.bias;
}

LaserWeights laserWeightsOf(const LaserFeatures& w, double bias) {
    return {w[0], w[1], w[2], w[3], w[4], w[5], w[6], bias};
}

std::string laserCoreKindName(LaserCoreKind kind) {
    switch (kind) {
        case LaserCoreKind::Merged:
            return "merged";
        case LaserCoreKind::Tinted:
            return "tinted";
        case LaserCoreKind::Plain:
            break;
    }
    return "plain";
}

std::optional<LaserCoreKind> laserCoreKindNamed(const std::string& name) {
    for (const LaserCoreKind kind : kLaserCoreKinds) {
        if (laserCoreKindName(kind) == name) return kind;
    }
    return std::nullopt;
}

const LaserWeights& LaserWeightSet::of(LaserCoreKind kind) const {
    return kind == LaserCoreKind::Merged ? merged : kind == LaserCoreKind::Tinted ? tinted : plain;
}

LaserWeights& LaserWeightSet::of(LaserCoreKind kind) {
    return const_cast<LaserWeights&>(std::as_const(*this).of(kind));
}

LaserWeightSet loadLaserWeights(const std::string& path) {
    static std::mutex mutex;
    static std::map<std::string, LaserWeightSet> cache;
    std::lock_guard<std::mutex> lock(mutex);
    if (const auto it = cache.find(path); it != cache.end()) return it->second;
    LaserWeightSet set = parse(path);
    cache.emplace(path, set);
    return set;
}

}  // namespace lasergrasp::core
