#include "vision/LaserSpotModel.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <stdexcept>
#include <utility>

#include <nlohmann/json.hpp>
#include <opencv2/ml.hpp>

#include "common/InputLimits.h"
#include "common/JsonInput.h"
#include "common/WholeFile.h"
#include "vision/LaserSpotFeatures.h"

namespace lasergrasp::core {

namespace {

constexpr const char* kTreesSuffix = ".trees.yml.gz";

/// The trees file named by a model JSON, beside it.
std::filesystem::path treesPath(const std::filesystem::path& json, const std::string& name) {
    return json.parent_path() / name;
}

cv::Ptr<cv::ml::Boost> loadTrees(const std::filesystem::path& path) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (ec) throw std::runtime_error(path.string() + " not found");
    if (size > inputLimits().textFileBytes()) {
        throw std::runtime_error(path.string() + " is larger than the " +
                                 std::to_string(inputLimits().textFileMib) +
                                 " MiB a text file may have (io.limits.text_file_mib)");
    }
    cv::Ptr<cv::ml::Boost> trees;
    try {
        trees = cv::ml::Boost::load(path.string());
    } catch (const cv::Exception& e) {
        throw std::runtime_error(path.string() + ": not an OpenCV boosted-trees file (" + e.msg +
                                 ")");
    }
    if (!trees || !trees->isTrained() || !trees->isClassifier() ||
        trees->getVarCount() != kLaserSpotFeatureCount) {
        throw std::runtime_error(path.string() + ": not a trained classifier of " +
                                 std::to_string(kLaserSpotFeatureCount) + " features");
    }
    return trees;
}

std::shared_ptr<const LaserSpotModel> parse(const std::string& path) {
    std::string text;
    try {
        text = readWholeFile(path);
    } catch (const WholeFileError& e) {
        throw std::runtime_error(path +
                                 ": cannot open the learned laser detector's model: " + e.what());
    }
    try {
        const nlohmann::json root = parseJsonWithin<nlohmann::json>(text);
        if (!root.is_object() || root.value("schema", 0) != 1) {
            throw std::runtime_error("not a schema 1 laser model file");
        }
        const auto& features = root.at("features");
        const auto& names = laserSpotFeatureNames();
        bool same = features.is_array() && features.size() == names.size();
        for (std::size_t i = 0; same && i < names.size(); ++i) {
            same = features[i].is_string() && features[i].get<std::string>() == names[i];
        }
        if (!same) {
            throw std::runtime_error(
                "fitted on other features than this build measures: fit it again with "
                "lasergrasp-cli fit-laser-model");
        }
        const auto trees = loadTrees(treesPath(path, root.at("trees").get<std::string>()));
        const auto& provenance = root.at("provenance");
        return std::make_shared<const LaserSpotModel>(
            trees, provenance.is_string() ? provenance.get<std::string>()
                                          : provenance.value("text", std::string()));
    } catch (const JsonInputError& e) {
        throw std::runtime_error(path + ": " + e.what());
    } catch (const nlohmann::json::exception& e) {
        throw std::runtime_error(path + ": " + e.what());
    } catch (const std::runtime_error& e) {
        throw std::runtime_error(path + ": " + e.what());
    }
}

}  // namespace

LaserSpotModel::LaserSpotModel(cv::Ptr<cv::ml::Boost> trees, std::string provenance)
    : trees_(std::move(trees)), provenance_(std::move(provenance)) {}

std::vector<double> LaserSpotModel::logOdds(const cv::Mat& features) const {
    std::vector<double> out(std::size_t(features.rows));
    if (features.rows == 0) return out;
    // PREDICT_SUM: the summed vote (RAW_OUTPUT alone gives the class index); all rows in one
    // call, as each call has a fixed cost far above one row's trees.
    cv::Mat votes;
    trees_->predict(features, votes, cv::ml::DTrees::PREDICT_SUM | cv::ml::StatModel::RAW_OUTPUT);
    for (int i = 0; i < features.rows; ++i) {
        out[std::size_t(i)] = 2.0 * double(votes.at<float>(i));
    }
    return out;
}

std::vector<double> LaserSpotModel::confidences(const cv::Mat& features) const {
    std::vector<double> out = logOdds(features);
    for (double& v : out) v = 1.0 / (1.0 + std::exp(-v));
    return out;
}

std::shared_ptr<const LaserSpotModel> loadLaserSpotModel(const std::string& path) {
    static std::mutex mutex;
    static std::map<std::string, std::shared_ptr<const LaserSpotModel>> cache;
    std::lock_guard<std::mutex> lock(mutex);
    if (const auto it = cache.find(path); it != cache.end()) return it->second;
    auto model = parse(path);
    cache.emplace(path, model);
    return model;
}

void saveLaserSpotModel(const LaserSpotModel& model, const std::string& path,
                        const std::string& fitJson, const std::string& checkedOn) {
    const std::filesystem::path json(path);
    const std::string treesName = json.stem().string() + kTreesSuffix;
    const std::filesystem::path trees = treesPath(json, treesName);
    std::error_code ec;
    if (!json.parent_path().empty()) std::filesystem::create_directories(json.parent_path(), ec);
    std::filesystem::remove(trees, ec);
    try {
        model.trees()->save(trees.string());
    } catch (const cv::Exception& e) {
        throw std::runtime_error(trees.string() + ": cannot write: " + e.msg);
    }
    if (!std::filesystem::is_regular_file(trees, ec)) {
        throw std::runtime_error(trees.string() + ": cannot write the trees");
    }
    nlohmann::json names = nlohmann::json::array();
    for (const char* name : laserSpotFeatureNames()) names.push_back(name);
    const nlohmann::json root = {
        {"schema", 1},
        {"about",
         "The learned laser detector's classifier (core/vision/LearnedLaserDetector): OpenCV "
         "boosted trees (Gentle AdaBoost) over the features of each bright spot, confidence = "
         "logistic(2 * vote). Written by lasergrasp-cli fit-laser-model."},
        {"provenance", {{"text", model.provenance()}, {"checked_on", checkedOn}}},
        {"features", names},
        {"trees", treesName},
        {"fit", nlohmann::json::parse(fitJson)}};
    std::ofstream out(path);
    out << root.dump(2) << '\n';
    if (!out) throw std::runtime_error(path + ": cannot write the model");
}

}  // namespace lasergrasp::core
