#include "eval/LaserSpotFit.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ml.hpp>

#include "eval/DetectionEvaluation.h"
#include "io/PcdFolderSequence.h"
#include "sim/CameraPipeline.h"
#include "sim/LaserPointer.h"
#include "vision/LearnedLaserDetector.h"

namespace lasergrasp::core {

namespace {

/// The labelled spots of one round: features (rows) and 1 at the dot, 0 elsewhere.
struct SpotSamples {
    cv::Mat features = cv::Mat(0, kLaserSpotFeatureCount, CV_32F);
    cv::Mat labels = cv::Mat(0, 1, CV_32S);
    int dots = 0;
    int others = 0;

    void add(const LaserSpotFeatures& f, bool dot) {
        features.push_back(
            cv::Mat(1, kLaserSpotFeatureCount, CV_32F, const_cast<float*>(f.data())));
        labels.push_back(dot ? 1 : 0);
        (dot ? dots : others) += 1;
    }
};

/// A learned detector set to `color` (as its user sets it to the pointer's) scoring with
/// `model` (none in a first round).
std::unique_ptr<LearnedLaserDetector> detectorFor(
    ParameterSet params, const std::string& color,
    const std::shared_ptr<const LaserSpotModel>& model) {
    params.set(param::vision_laser_color, color);
    LearnedLaserSettings s = LearnedLaserSettings::withoutModel(params);
    s.model = model;
    return std::make_unique<LearnedLaserDetector>(std::move(s));
}

/// Adds the spots the detector measured in its last frame, labelled by their distance to the
/// dot (none: no dot in the frame): the dot within options.hitRadiusPx when it is observable,
/// left out a little farther (its halo's peaks), another spot beyond, kept when `keepOther`.
void addLabelledSpots(const LearnedLaserDetector& detector, std::optional<cv::Point2f> dot,
                      bool observable, const LaserSpotFitOptions& options,
                      const std::function<bool()>& keepOther, SpotSamples& samples) {
    for (const LaserSpot& s : detector.lastSpots()) {
        const double d = dot ? cv::norm(s.centre - *dot) : 1e9;
        const bool isDot = observable && d <= options.hitRadiusPx;
        if (!isDot && (d <= options.ignoreRadiusPx || !keepOther())) continue;
        samples.add(s.features, isDot);
    }
}

/// Adds the spots of one seed's benchmark frames, run through a detector with `model`.
void addSpots(const Scene& scene, const ParameterSet& params, std::uint64_t seed,
              const std::shared_ptr<const LaserSpotModel>& model,
              const LaserSpotFitOptions& options, SpotSamples& samples) {
    DetectionEvalOptions frames;
    frames.seed = seed;
    frames.frames = options.framesPerSeed;
    frames.randomCamera = true;
    std::unique_ptr<LearnedLaserDetector> detector;
    std::string detectorColor;
    cv::RNG keep(seed * 2654435761u + 3);
    const auto keepOther = [&] { return keep.uniform(0.0, 1.0) < options.otherShare; };
    forEachEvaluationFrame(scene, params, frames, [&](const EvaluationFrame& f) {
        if (!detector || detectorColor != f.pointerColor) {
            detector = detectorFor(params, f.pointerColor, model);
            detectorColor = f.pointerColor;
        }
        detector->detect(f.simulated.frame.color);
        const LaserTruth& truth = f.simulated.truth.laser;
        addLabelledSpots(*detector, truth.visible ? std::optional(truth.pixel) : std::nullopt,
                         laserObservable(truth, frames.minObservableLevels), options, keepOther,
                         samples);
    });
}

/// A random view of a real frame: cropped to 60-100 % of it, scaled back and maybe mirrored,
/// so that few frames give many backgrounds.
cv::Mat backgroundView(const cv::Mat& image, cv::RNG& rng) {
    const double scale = rng.uniform(0.6, 1.0);
    const cv::Size crop(int(image.cols * scale), int(image.rows * scale));
    const cv::Rect window(rng.uniform(0, image.cols - crop.width + 1),
                          rng.uniform(0, image.rows - crop.height + 1), crop.width, crop.height);
    cv::Mat view;
    cv::resize(image(window), view, image.size(), 0.0, 0.0, cv::INTER_AREA);
    if (rng.uniform(0, 2) == 1) cv::flip(view, view, 1);
    return view;
}

cv::Mat readBackground(const std::string& path) {
    const cv::Mat image =
        isPcdFile(path) ? frameFromOrganizedPcd(path).color : cv::imread(path, cv::IMREAD_COLOR);
    if (image.empty() || image.type() != CV_8UC3) {
        throw std::runtime_error(path + ": not a colour image or organized colour cloud");
    }
    return image;
}

/// Paints 0-4 static highlights on `view` (glints, lamps, white print: soft blobs of light, white
/// or faintly tinted, from the dot's size to several times it). They are what a single frame
/// most easily takes for a dot; painted here, they are other spots.
void paintHighlights(cv::Mat& view, cv::RNG& rng) {
    const int count = rng.uniform(0, 5);
    cv::Mat light(view.size(), CV_32FC3);
    for (int i = 0; i < count; ++i) {
        const cv::Point2f c(float(rng.uniform(0.0, double(view.cols))),
                            float(rng.uniform(0.0, double(view.rows))));
        const double sigma = std::exp(rng.uniform(std::log(0.8), std::log(6.0)));
        const double peak = rng.uniform(40.0, 400.0);
        cv::Vec3f tint;
        for (int k = 0; k < 3; ++k) tint[k] = float(peak * rng.uniform(0.8, 1.0));
        light.setTo(cv::Scalar::all(0));
        const int reach = int(std::ceil(3.0 * sigma));
        for (int y = std::max(0, int(c.y) - reach); y <= std::min(view.rows - 1, int(c.y) + reach);
             ++y) {
            for (int x = std::max(0, int(c.x) - reach);
                 x <= std::min(view.cols - 1, int(c.x) + reach); ++x) {
                const double d2 = (x - c.x) * (x - c.x) + (y - c.y) * (y - c.y);
                light.at<cv::Vec3f>(y, x) = tint * float(std::exp(-0.5 * d2 / (sigma * sigma)));
            }
        }
        cv::Mat lit;
        view.convertTo(lit, CV_32FC3);
        lit += light;
        lit.convertTo(view, CV_8UC3);  // saturates: a bright glint clips
    }
}

/// Adds the spots of options.backgroundEpisodes episodes painted on one real frame.
void addRealBackgroundSpots(const cv::Mat& background, std::uint64_t seed,
                            const ParameterSet& params,
                            const std::shared_ptr<const LaserSpotModel>& model,
                            const LaserSpotFitOptions& options, SpotSamples& samples) {
    cv::RNG rng(seed);
    constexpr double kFocalPx = 525.0;  // a Kinect-like camera, as the real frames are
    constexpr double kMarginPx = 20.0;
    for (int e = 0; e < options.backgroundEpisodes; ++e) {
        ParameterSet episode = params;
        randomiseCamera(episode, rng);
        const auto detector = detectorFor(episode, episode.get(param::sim_laser_color), model);
        cv::Mat view = backgroundView(background, rng);
        paintHighlights(view, rng);
        CameraPipeline camera(CameraPipelineSettings::fromParameters(episode), view.size(),
                              seed * 7919 + std::uint64_t(e));
        const LaserSettings laser = LaserSettings::fromParameters(episode);
        const double z = rng.uniform(0.6, 1.5);  // m: the table from a wheelchair's camera
        const double coreRadiusPx =
            std::max(1.0, kFocalPx * 1e-3 * (laser.spotRadiusMm + laser.divergenceMrad * z) / z);
        const bool withDot = rng.uniform(0.0, 1.0) < 0.75;
        cv::Point2f dot(float(rng.uniform(kMarginPx, view.cols - kMarginPx)),
                        float(rng.uniform(kMarginPx, view.rows - kMarginPx)));
        for (int f = 0; f < options.episodeFrames; ++f) {
            cv::Mat image = view.clone();
            DotLight light = DotLight::of(laser);
            light.power *= camera.expose(image, f / 30.0);
            dot += cv::Point2f(float(rng.gaussian(0.4)), float(rng.gaussian(0.4)));  // tremor
            const bool observable =
                withDot && LaserPointer::drawDot(image, dot, coreRadiusPx, light) >= 30.0;
            camera.develop(image, rng);
            detector->detect(image);
            addLabelledSpots(
                *detector, withDot ? std::optional(dot) : std::nullopt, observable, options,
                [] { return true; }, samples);
        }
    }
}

cv::Ptr<cv::ml::Boost> fitTrees(const SpotSamples& s, const LaserSpotFitOptions& options) {
    if (s.dots == 0 || s.others == 0) {
        throw std::runtime_error(std::string("fitting the laser model: no ") +
                                 (s.dots == 0 ? "dot" : "other spot") + " to fit on");
    }
    cv::Ptr<cv::ml::Boost> trees = cv::ml::Boost::create();
    trees->setBoostType(cv::ml::Boost::GENTLE);
    trees->setWeakCount(options.trees);
    trees->setMaxDepth(options.depth);
    trees->setWeightTrimRate(0.95);
    trees->setUseSurrogates(false);
    // The classes weigh alike, whatever their counts: the priors scale each class's weight.
    trees->setPriors(cv::Mat_<float>({1, 2}, {float(s.dots), float(s.others)}));
    trees->train(cv::ml::TrainData::create(s.features, cv::ml::ROW_SAMPLE, s.labels));
    return trees;
}

std::string seedList(const std::vector<std::uint64_t>& seeds) {
    std::ostringstream out;
    for (std::size_t i = 0; i < seeds.size(); ++i) out << (i ? ", " : "") << seeds[i];
    return out.str();
}

}  // namespace

std::string LaserSpotFitResult::fitJson() const {
    const auto round4 = [](double v) { return std::round(v * 1e4) / 1e4; };
    return nlohmann::json{{"dots", dots},
                          {"others", others},
                          {"dots_above_half", round4(dotsAboveHalf)},
                          {"others_below_half", round4(othersBelowHalf)},
                          {"seconds", std::round(seconds)}}
        .dump();
}

LaserSpotFitResult fitLaserSpotModel(const Scene& scene, const ParameterSet& params,
                                     const LaserSpotFitOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    std::ostringstream provenance;
    provenance << "Gentle AdaBoost, " << options.trees << " trees of depth " << options.depth
               << ", on the spots of " << options.framesPerSeed
               << " eval-detection frames of each of sim.seed " << seedList(options.seeds)
               << " (a colour camera and pointer drawn per episode; the detector set to the "
                  "pointer's colour), "
               << options.otherShare << " of the other spots kept, the classes weighed alike, "
               << options.rounds << " rounds (each after the first run with the model before)";
    std::vector<cv::Mat> backgrounds;
    for (const std::string& path : options.realBackgrounds) {
        backgrounds.push_back(readBackground(path));
        std::filesystem::path name(path);
        provenance << (backgrounds.size() == 1 ? "; dots painted through the same cameras on "
                                                 "random views of the real frames "
                                               : ", ")
                   << name.parent_path().filename().string() << "/" << name.filename().string();
    }
    if (!backgrounds.empty()) {
        provenance << " (" << options.backgroundEpisodes << " episodes of " << options.episodeFrames
                   << " frames each, every spot kept)";
    }
    LaserSpotFitResult result;
    for (int round = 0; round < std::max(1, options.rounds); ++round) {
        SpotSamples samples;
        for (const std::uint64_t seed : options.seeds) {
            addSpots(scene, params, seed, result.model, options, samples);
        }
        for (std::size_t i = 0; i < backgrounds.size(); ++i) {
            addRealBackgroundSpots(backgrounds[i], 1000 + i, params, result.model, options,
                                   samples);
        }
        const cv::Ptr<cv::ml::Boost> trees = fitTrees(samples, options);
        result.model = std::make_shared<const LaserSpotModel>(trees, provenance.str());
        const std::vector<double> p = result.model->confidences(samples.features);
        int dotsAbove = 0, othersBelow = 0;
        for (int i = 0; i < samples.features.rows; ++i) {
            const bool dot = samples.labels.at<int>(i) == 1;
            dotsAbove += dot && p[std::size_t(i)] > 0.5 ? 1 : 0;
            othersBelow += !dot && p[std::size_t(i)] <= 0.5 ? 1 : 0;
        }
        result.dots = samples.dots;
        result.others = samples.others;
        result.dotsAboveHalf = double(dotsAbove) / samples.dots;
        result.othersBelowHalf = double(othersBelow) / samples.others;
    }
    result.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
}

}  // namespace lasergrasp::core
