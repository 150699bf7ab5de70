#include "vision/LearnedLaserDetector.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "common/Paths.h"
#include "vision/LaserDetector.h"

namespace lasergrasp::core {

namespace {

constexpr int kAddedSeeds = 3;             // added-light peaks seeded per frame, strongest first
constexpr double kAddedSeedSpacing = 4.0;  // px: an added peak this near a bright spot is it
constexpr float kDefaultBoxHalfPx = 3.0f;  // px: the dot's box when box_half_px is 0

double logistic(double x) {
    return 1.0 / (1.0 + std::exp(-x));
}

}  // namespace

LearnedLaserSettings LearnedLaserSettings::fromParameters(const ParameterSet& params) {
    LearnedLaserSettings s = withoutModel(params);
    s.model =
        loadLaserSpotModel(resolveResourcePath(params.get(param::vision_laser_learned_model)));
    return s;
}

LearnedLaserSettings LearnedLaserSettings::withoutModel(const ParameterSet& params) {
    LearnedLaserSettings s;
    const std::string color = params.get(param::vision_laser_color);
    s.colors = color == "auto" ? std::vector<LaserColor>{LaserColor::Red, LaserColor::Green}
                               : std::vector<LaserColor>{laserColorNamed(color)};
    s.seeds.contrast = params.get(param::vision_laser_learned_seed_contrast);
    s.seeds.limit = params.get(param::vision_laser_learned_max_seeds);
    s.minConfidence = params.get(param::vision_laser_learned_min_confidence);
    s.boxHalfPx = params.get(param::vision_laser_box_half_px);
    s.prior = TemporalPrior::Settings::fromParameters(params);
    s.change = AddedLightSettings::fromParameters(params);
    s.addedSeedLight = params.get(param::vision_laser_change_dot_added);
    return s;
}

LearnedLaserDetector::LearnedLaserDetector(const ParameterSet& params)
    : LearnedLaserDetector(LearnedLaserSettings::fromParameters(params)) {}

LearnedLaserDetector::LearnedLaserDetector(LearnedLaserSettings settings)
    : settings_(std::move(settings)),
      finder_(settings_.seeds),
      change_(settings_.change),
      prior_(settings_.prior) {}

std::string LearnedLaserDetector::name() const {
    return "laser-learned";
}

void LearnedLaserDetector::reset() {
    prior_.reset();
    change_.reset();
}

std::vector<LaserSpot> LearnedLaserDetector::seedSpots(const cv::Mat& bgr) {
    std::vector<LaserSpot> seeds = finder_.spots(bgr);
    if (!change_.ready()) return seeds;
    // A light blur so that one noisy pixel cannot outshine a dot's core.
    cv::GaussianBlur(change_.added(), addedBlur_, {5, 5}, 1.0);
    for (int i = 0; i < kAddedSeeds; ++i) {
        double peak = 0.0;
        cv::Point at;
        cv::minMaxLoc(addedBlur_, nullptr, &peak, nullptr, &at);
        if (peak < settings_.addedSeedLight) break;
        cv::circle(addedBlur_, at, int(kAddedSeedSpacing), cv::Scalar(0), cv::FILLED);
        const bool known = std::any_of(seeds.begin(), seeds.end(), [&](const LaserSpot& s) {
            return cv::norm(s.centre - cv::Point2f(at)) < kAddedSeedSpacing;
        });
        if (known) continue;
        LaserSpot spot = finder_.spotAt(cv::Point2f(at));
        spot.fromAddedLight = true;
        seeds.push_back(spot);
    }
    return seeds;
}

LaserResult LearnedLaserDetector::detect(const cv::Mat& bgr) {
    requireBgrImage(bgr, "laser detector");
    change_.measure(bgr);
    const std::vector<LaserSpot> seeds = seedSpots(bgr);
    const AddedLight* added = change_.ready() ? &change_ : nullptr;
    spots_.clear();
    for (const LaserSpot& seed : seeds) {
        const auto features = finder_.measure(bgr, seed, settings_.colors, added);
        for (std::size_t i = 0; i < features.size(); ++i) {
            LaserSpot spot = seed;
            spot.color = settings_.colors[i];
            spot.features = features[i];
            spots_.push_back(spot);
        }
    }
    score();
    LaserResult result = decide(int(seeds.size()));
    change_.learn(result.laser ? std::optional<cv::Point2f>(result.laser->centre()) : std::nullopt);
    return result;
}

void LearnedLaserDetector::score() {
    if (!settings_.model || spots_.empty()) return;
    features_.create(int(spots_.size()), kLaserSpotFeatureCount, CV_32F);
    for (std::size_t i = 0; i < spots_.size(); ++i) {
        std::copy(spots_[i].features.begin(), spots_[i].features.end(),
                  features_.ptr<float>(int(i)));
    }
    const std::vector<double> logOdds = settings_.model->logOdds(features_);
    for (std::size_t i = 0; i < spots_.size(); ++i) {
        LaserSpot& s = spots_[i];
        s.nearPrior = prior_.favours(s.centre);
        s.confidence = logistic(logOdds[i] + (s.nearPrior ? prior_.bonus() : 0.0));
    }
    std::stable_sort(spots_.begin(), spots_.end(), [](const LaserSpot& a, const LaserSpot& b) {
        return a.confidence > b.confidence;
    });
}

LaserResult LearnedLaserDetector::decide(int seeds) {
    LaserResult result;
    result.candidates = seeds;
    const LaserSpot* best = spots_.empty() ? nullptr : &spots_.front();
    if (best && settings_.model && best->confidence >= settings_.minConfidence) {
        const float half =
            settings_.boxHalfPx > 0.0 ? float(settings_.boxHalfPx) : kDefaultBoxHalfPx;
        prior_.found(best->centre);
        return laserFoundAt(best->centre, half, best->confidence, laserChannel(best->color), seeds,
                            name());
    }
    prior_.missed();
    if (!settings_.model) {
        result.status = "no laser: the learned detector has no model";
    } else if (!best) {
        result.status = "no laser: no bright spot";
    } else {
        result.status = "no laser: " + std::to_string(seeds) + " bright spot" +
                        (seeds == 1 ? "" : "s") + ", none laser-like (best " +
                        numberText(best->confidence, "%.2f") + " at " + pixelText(best->centre) +
                        ")";
    }
    return result;
}

std::unique_ptr<LaserDetectorStage> makeLaserDetector(const ParameterSet& params) {
    if (params.get(param::vision_laser_detector) == "learned") {
        return std::make_unique<LearnedLaserDetector>(params);
    }
    return std::make_unique<LaserDetector>(params);
}

}  // namespace lasergrasp::core
