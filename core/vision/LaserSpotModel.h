#pragma once

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace cv::ml {
class Boost;
}

namespace lasergrasp::core {

/// The learned laser detector's classifier: OpenCV's boosted trees (Gentle AdaBoost) over
/// LaserSpotFeatures, fitted on the randomised simulation by `lasergrasp-cli fit-laser-model`,
/// with where it was fitted. Read-only once made, so one model serves every detector.
class LaserSpotModel {
public:
    /// A model of these trees (two classes, labels 0: other spot, 1: the dot).
    LaserSpotModel(cv::Ptr<cv::ml::Boost> trees, std::string provenance);

    /// The log-odds that each row of `features` (CV_32FC1, one row of kLaserSpotFeatureCount
    /// per spot) is the dot: twice the trees' summed vote, which Gentle AdaBoost fits to half
    /// the log-odds.
    std::vector<double> logOdds(const cv::Mat& features) const;
    /// The confidences, 0..1: the logistic of logOdds().
    std::vector<double> confidences(const cv::Mat& features) const;
    /// What data and seeds it was fitted on.
    const std::string& provenance() const { return provenance_; }
    /// The trees (for saving).
    const cv::Ptr<cv::ml::Boost>& trees() const { return trees_; }

private:
    cv::Ptr<cv::ml::Boost> trees_;
    std::string provenance_;
};

/// Reads a model file (resources/models/laser-spot-model.json: schema 1, "features" naming
/// laserSpotFeatureNames() in order, "trees" the OpenCV file beside it). Throws
/// std::runtime_error naming the file and the problem (missing, corrupt, fitted on other
/// features). Files are read once per path and cached.
std::shared_ptr<const LaserSpotModel> loadLaserSpotModel(const std::string& path);

/// Writes `model` as `path` (the JSON, with `fit` as its "fit" object and `checkedOn` as the
/// provenance's "checked_on") and its trees beside it. Throws std::runtime_error when a file
/// cannot be written.
void saveLaserSpotModel(const LaserSpotModel& model, const std::string& path,
                        const std::string& fitJson, const std::string& checkedOn);

}  // namespace lasergrasp::core
