#include "eval/LaserWeightFit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "eval/DetectionEvaluation.h"
#include "vision/LaserDetector.h"

namespace lasergrasp::core {

namespace {

constexpr int kFeatures = int(std::tuple_size_v<LaserFeatures>);

std::array<float, kFeatures> featuresOf(const LaserCandidate& c) {
    const LaserFeatures f = laserFeaturesOf(c);
    std::array<float, kFeatures> out;
    std::transform(f.begin(), f.end(), out.begin(), [](double v) { return float(v); });
    return out;
}

/// The gated candidates of one kind: features (rows) and 1 at the dot, 0 elsewhere.
struct Samples {
    cv::Mat features = cv::Mat(0, kFeatures, CV_32F);
    cv::Mat labels = cv::Mat(0, 1, CV_32F);
    void add(const LaserCandidate& c, bool dot) {
        const auto f = featuresOf(c);
        features.push_back(cv::Mat(1, kFeatures, CV_32F, const_cast<float*>(f.data())).clone());
        labels.push_back(dot ? 1.0f : 0.0f);
    }
    int count(float label) const { return cv::countNonZero(labels == label); }
};

/// Logistic regression by Newton's method (IRLS) on standardised features, with a light ridge so
/// that separable data keeps finite weights: the dots together weigh 1, the others together
/// `falseDotCost` (1: class-balanced, the classes are far from equal in number). Written
/// out (a few lines of Eigen) because OpenCV's ml::LogisticRegression, plain gradient descent,
/// was still far from the optimum after 5000 iterations here. `fixedZero` features are left out.
LaserWeights fitOne(const Samples& s, const std::vector<int>& fixedZero, double falseDotCost,
                    LaserFitCounts& counts) {
    counts.dots = s.count(1.0f);
    counts.others = s.count(0.0f);
    if (counts.dots == 0 || counts.others == 0) {
        throw std::runtime_error("no " + std::string(counts.dots == 0 ? "dot" : "other") +
                                 " candidate to fit on");
    }
    const int n = s.features.rows;
    Eigen::MatrixXd x(n, kFeatures + 1);
    Eigen::VectorXd y(n), weight(n);
    for (int i = 0; i < n; ++i) {
        x(i, 0) = 1.0;
        for (int j = 0; j < kFeatures; ++j) x(i, j + 1) = s.features.at<float>(i, j);
        y(i) = s.labels.at<float>(i);
        weight(i) = y(i) > 0.5 ? 1.0 / (1.0 + falseDotCost) / counts.dots
                               : falseDotCost / (1.0 + falseDotCost) / counts.others;
    }
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(kFeatures + 1);
    Eigen::VectorXd scale = Eigen::VectorXd::Ones(kFeatures + 1);
    for (int j = 1; j <= kFeatures; ++j) {
        mean(j) = x.col(j).mean();
        const double sd = std::sqrt((x.col(j).array() - mean(j)).square().mean());
        const bool unused = std::find(fixedZero.begin(), fixedZero.end(), j - 1) != fixedZero.end();
        scale(j) = unused || sd < 1e-9 ? 0.0 : 1.0 / sd;
        x.col(j) = (x.col(j).array() - mean(j)) * scale(j);
    }
    constexpr double kRidge = 1e-4;
    Eigen::VectorXd theta = Eigen::VectorXd::Zero(kFeatures + 1);
    for (int iteration = 0; iteration < 50; ++iteration) {
        const Eigen::VectorXd prob = (1.0 / (1.0 + (-(x * theta)).array().exp())).matrix();
        const Eigen::VectorXd gradient =
            x.transpose() * (weight.array() * (prob - y).array()).matrix() + kRidge * theta;
        const Eigen::VectorXd curvature = weight.array() * prob.array() * (1.0 - prob.array());
        Eigen::MatrixXd hessian = x.transpose() * curvature.asDiagonal() * x;
        hessian.diagonal().array() += kRidge;
        const Eigen::VectorXd step = hessian.ldlt().solve(gradient);
        theta -= step;
        if (step.norm() < 1e-8) break;
    }
    LaserFeatures w{};
    double bias = theta(0);
    for (int j = 0; j < kFeatures; ++j) {
        w[j] = theta(j + 1) * scale(j + 1);
        bias -= w[j] * mean(j + 1);
    }
    const LaserWeights out = laserWeightsOf(w, bias);
    int dotsAbove = 0, othersBelow = 0;
    for (int i = 0; i < n; ++i) {
        double score = out.bias;
        for (int j = 0; j < kFeatures; ++j) score += w[j] * s.features.at<float>(i, j);
        if (y(i) > 0.5) dotsAbove += score > 0.0 ? 1 : 0;
        if (y(i) < 0.5) othersBelow += score <= 0.0 ? 1 : 0;
    }
    counts.dotsAboveHalf = double(dotsAbove) / counts.dots;
    counts.othersBelowHalf = double(othersBelow) / counts.others;
    return out;
}

nlohmann::json weightsJson(const LaserWeights& w) {
    const auto round4 = [](double v) { return std::round(v * 1e4) / 1e4; };
    return {{"halo_median", round4(w.haloMedian)},     {"halo_upper", round4(w.haloUpper)},
            {"roundness", round4(w.roundness)},        {"saturated_near", round4(w.saturatedNear)},
            {"saturated_far", round4(w.saturatedFar)}, {"added_known", round4(w.addedKnown)},
            {"added_light", round4(w.addedLight)},     {"bias", round4(w.bias)}};
}

std::string seedList(const std::vector<std::uint64_t>& seeds) {
    std::ostringstream out;
    for (std::size_t i = 0; i < seeds.size(); ++i) out << (i ? ", " : "") << seeds[i];
    return out.str();
}

/// Adds the gated candidates of one seed's benchmark frames to the samples of their kind.
void addCandidates(const Scene& scene, const ParameterSet& params, std::uint64_t seed,
                   bool randomCamera, const LaserFitOptions& options,
                   std::array<Samples, kLaserCoreKinds.size()>& samples) {
    DetectionEvalOptions frames;
    frames.seed = seed;
    frames.frames = options.framesPerSeed;
    frames.randomCamera = randomCamera;
    // Set to each episode's pointer colour, as the user sets it.
    ParameterSet detectorParams = params;
    auto detector = std::make_unique<LaserDetector>(detectorParams);
    forEachEvaluationFrame(scene, params, frames, [&](const EvaluationFrame& f) {
        if (detectorParams.get(param::vision_laser_color) != f.pointerColor) {
            detectorParams.set(param::vision_laser_color, f.pointerColor);
            detector = std::make_unique<LaserDetector>(detectorParams);
        }
        detector->detect(f.simulated.frame.color);
        const LaserTruth& truth = f.simulated.truth.laser;
        const bool observable = laserObservable(truth, frames.minObservableLevels);
        for (const LaserCandidate& c : detector->lastCandidates()) {
            if (!c.rejection.empty() || c.fromAddedLight) continue;
            const bool dot = observable && cv::norm(c.centre - truth.pixel) <= options.hitRadiusPx;
            samples.at(int(c.kind())).add(c, dot);
        }
    });
}

}  // namespace

LaserFitResult fitLaserWeights(const Scene& scene, const ParameterSet& params,
                               const LaserFitOptions& options) {
    std::array<Samples, kLaserCoreKinds.size()> samples;
    for (const std::uint64_t seed : options.seeds) {
        addCandidates(scene, params, seed, options.randomCamera, options, samples);
    }
    for (const std::uint64_t seed : options.idealSeeds) {
        addCandidates(scene, params, seed, false, options, samples);
    }
    LaserFitResult result;
    result.kept = options.kept;
    result.keptFrom = options.keptFrom;
    try {
        const LaserWeightSet kept =
            options.kept.empty() ? LaserWeightSet{} : loadLaserWeights(options.keptFrom);
        for (const LaserCoreKind kind : kLaserCoreKinds) {
            if (result.wasKept(kind)) {
                result.weights.of(kind) = kept.of(kind);
                continue;
            }
            const std::vector<int> fixedZero =
                kind == LaserCoreKind::Merged ? std::vector<int>{2} : std::vector<int>{};
            try {
                result.weights.of(kind) = fitOne(samples.at(int(kind)), fixedZero,
                                                 options.falseDotCost, result.counts.at(int(kind)));
            } catch (const std::runtime_error& e) {
                throw std::runtime_error(laserCoreKindName(kind) + " cores: " + e.what());
            }
        }
    } catch (const std::runtime_error& e) {
        throw std::runtime_error(std::string("fitting the laser weights: ") + e.what());
    }
    std::vector<std::string> sources;
    if (!options.seeds.empty()) {
        sources.push_back("sim.seed " + seedList(options.seeds) +
                          (options.randomCamera ? " (a colour camera and pointer drawn per episode)"
                                                : " (the parameters' camera)"));
    }
    if (!options.idealSeeds.empty()) {
        sources.push_back("sim.seed " + seedList(options.idealSeeds) + " (the parameters' camera)");
    }
    std::ostringstream provenance;
    provenance << "logistic regression (Newton's method) on the gated candidates of "
               << options.framesPerSeed << " eval-detection frames of each of ";
    for (std::size_t i = 0; i < sources.size(); ++i) provenance << (i ? " and " : "") << sources[i];
    provenance << "; the other candidates together weigh " << options.falseDotCost
               << " times the dots";
    result.weights.provenance = provenance.str();
    return result;
}

std::string LaserFitResult::toJson(const std::string& checkedOn) const {
    const auto countsJson = [](const LaserFitCounts& c) {
        return nlohmann::json{{"dots", c.dots},
                              {"others", c.others},
                              {"dots_above_half", std::round(c.dotsAboveHalf * 1e4) / 1e4},
                              {"others_below_half", std::round(c.othersBelowHalf * 1e4) / 1e4}};
    };
    nlohmann::json out = {
        {"schema", 1},
        {"about",
         "Logistic weights of the classical laser detector's candidate features "
         "(core/vision/LaserDetector): score = sum(weight * feature) + bias, confidence = "
         "logistic(score). Written by lasergrasp-cli fit-laser-weights."},
        {"provenance",
         {{"method", "lasergrasp-cli fit-laser-weights"},
          {"fitted_on", weights.provenance},
          {"checked_on", checkedOn},
          {"real_data", "none fitted on; the real photos are a check (eval-laser-photos)"}}},
        {"fit", nlohmann::json::object()}};
    for (const LaserCoreKind kind : kLaserCoreKinds) {
        const std::string name = laserCoreKindName(kind);
        out[name] = weightsJson(weights.of(kind));
        if (wasKept(kind)) {
            out["provenance"][name] = "not fitted: kept from " + keptFrom;
        } else {
            out["fit"][name] = countsJson(of(kind));
        }
    }
    return out.dump(2) + "\n";
}

bool LaserFitResult::wasKept(LaserCoreKind kind) const {
    return std::find(kept.begin(), kept.end(), kind) != kept.end();
}

}  // namespace lasergrasp::core
