#include "vision/CnnModelConfig.h"

#include <filesystem>
#include <set>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/JsonInput.h"
#include "common/JsonMessage.h"
#include "common/WholeFile.h"

namespace lasergrasp::core {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::set<std::string> kKnownKeys = {
    "description",     "name",          "format", "model",    "weights", "names", "input_size",
    "score_threshold", "nms_threshold", "resize", "class_map"};

/// Reads keys of one JSON object and turns every problem into a message naming the file.
class JsonReader {
public:
    JsonReader(const json& root, std::string path) : root_(root), path_(std::move(path)) {}

    [[noreturn]] void fail(const std::string& problem) const {
        throw CnnModelError(path_ + ": " + problem);
    }

    const json& require(const std::string& key) const {
        if (!root_.contains(key)) fail("missing key \"" + key + "\"");
        return root_.at(key);
    }

    std::string text(const std::string& key) const {
        const json& v = require(key);
        if (!v.is_string() || v.get<std::string>().empty()) {
            fail("\"" + key + "\" must be a non-empty string, got " + jsonValueForMessage(v));
        }
        return v.get<std::string>();
    }

    /// One of a fixed set of strings, as its enum value; an empty fallback makes the key required.
    template <typename E>
    E choice(const std::string& key, const std::string& fallback,
             const std::vector<std::pair<std::string, E>>& allowed) const {
        const std::string value = root_.contains(key) || fallback.empty() ? text(key) : fallback;
        std::string list;
        for (const auto& [name, e] : allowed) {
            if (name == value) return e;
            list += (list.empty() ? "\"" : " or \"") + name + "\"";
        }
        fail("\"" + key + "\" must be " + list + ", got \"" + value + "\"");
    }

    int integer(const std::string& key, int fallback) const {
        if (!root_.contains(key)) return fallback;
        const json& v = root_.at(key);
        if (!v.is_number_integer())
            fail("\"" + key + "\" must be an integer, got " + jsonValueForMessage(v));
        return v.get<int>();
    }

    float fraction(const std::string& key, float fallback) const {
        if (!root_.contains(key)) return fallback;
        const json& v = root_.at(key);
        if (!v.is_number() || v.get<double>() < 0.0 || v.get<double>() > 1.0) {
            fail("\"" + key + "\" must be a number in [0, 1], got " + jsonValueForMessage(v));
        }
        return v.get<float>();
    }

private:
    const json& root_;
    std::string path_;
};

std::string resolve(const std::string& path, const std::string& dataRoot) {
    const fs::path p(path);
    return (p.is_absolute() ? p : fs::path(dataRoot) / p).lexically_normal().string();
}

}  // namespace

CnnModelConfig loadCnnModelConfig(const std::string& jsonPath, const std::string& dataRoot) {
    std::string text;
    try {
        text = readWholeFile(jsonPath);
    } catch (const WholeFileError& e) {
        throw CnnModelError(jsonPath + ": cannot open the model config file: " + e.what());
    }
    json root;
    try {
        root = parseJsonWithin<json>(text);
    } catch (const JsonInputError& e) {  // a syntax error, a number overflow (1e400), too deep
        throw CnnModelError(jsonPath + ": not valid JSON: " + e.what());
    }
    const JsonReader reader(root, jsonPath);
    if (!root.is_object()) reader.fail("expected a JSON object");
    for (const auto& item : root.items()) {
        if (kKnownKeys.count(item.key()) == 0) reader.fail("unknown key \"" + item.key() + "\"");
    }

    CnnModelConfig config;
    config.configPath = jsonPath;
    config.name = reader.text("name");
    config.format = reader.choice<CnnModelFormat>(
        "format", "", {{"darknet", CnnModelFormat::Darknet}, {"onnx", CnnModelFormat::Onnx}});
    config.modelPath = resolve(reader.text("model"), dataRoot);
    if (config.format == CnnModelFormat::Darknet) {
        config.weightsPath = resolve(reader.text("weights"), dataRoot);
    }
    config.namesPath = resolve(reader.text("names"), dataRoot);
    config.inputSize = reader.integer("input_size", config.inputSize);
    // Each format's usual convention when the file does not say.
    config.resize = reader.choice<CnnResizeMode>(
        "resize", config.format == CnnModelFormat::Darknet ? "stretch" : "letterbox",
        {{"stretch", CnnResizeMode::Stretch}, {"letterbox", CnnResizeMode::Letterbox}});
    config.scoreThreshold = reader.fraction("score_threshold", config.scoreThreshold);
    config.nmsThreshold = reader.fraction("nms_threshold", config.nmsThreshold);

    const json& classMap = reader.require("class_map");
    if (!classMap.is_object() || classMap.empty()) {
        reader.fail("\"class_map\" must be a non-empty object {model class: kind or \"laser\"}");
    }
    for (const auto& [modelClass, target] : classMap.items()) {
        if (!target.is_string()) {
            reader.fail("class_map[\"" + modelClass + "\"] must be a string, got " +
                        jsonValueForMessage(target));
        }
        config.classMap[modelClass] = target.get<std::string>();
    }
    return config;
}

CnnModelConfig cnnModelConfigForFile(const std::string& path, const std::string& dataRoot,
                                     const CnnModelConfig& defaults) {
    const fs::path file(path);
    const std::string ext = file.extension().string();
    if (ext == ".json") return loadCnnModelConfig(path, dataRoot);
    if (ext != ".cfg" && ext != ".onnx") {
        throw CnnModelError(
            path + ": expected a .json model description, a Darknet .cfg or an .onnx file");
    }
    if (!fs::exists(file)) throw CnnModelError(path + ": file not found");
    CnnModelConfig config = defaults;
    config.configPath = path;
    config.name = file.stem().string();
    config.modelPath = path;
    config.format = ext == ".cfg" ? CnnModelFormat::Darknet : CnnModelFormat::Onnx;
    config.weightsPath = ext == ".cfg" ? fs::path(file).replace_extension(".weights").string() : "";
    config.namesPath.clear();
    for (const auto& entry :
         fs::directory_iterator(file.parent_path().empty() ? "." : file.parent_path())) {
        if (entry.path().extension() != ".names") continue;
        if (!config.namesPath.empty()) {
            throw CnnModelError(
                path + ": more than one .names file beside the model; give a .json description");
        }
        config.namesPath = entry.path().string();
    }
    if (config.namesPath.empty()) throw CnnModelError(path + ": no .names file beside the model");
    return config;
}

CnnModelConfig applyCnnParameters(CnnModelConfig config, const ParameterSet& params) {
    if (const int size = params.get(param::vision_cnn_input_size); size != 0)
        config.inputSize = size;
    if (const double s = params.get(param::vision_cnn_score_threshold); s != 0.0) {
        config.scoreThreshold = static_cast<float>(s);
    }
    if (const double n = params.get(param::vision_cnn_nms_threshold); n != 0.0) {
        config.nmsThreshold = static_cast<float>(n);
    }
    return config;
}

}  // namespace lasergrasp::core
