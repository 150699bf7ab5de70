#include "eval/SegmentationEvaluation.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include <pcl/conversions.h>
#include <pcl/point_types.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cloud/ClusterPixels.h"
#include "cloud/TabletopSegmenter.h"
#include "common/Percentiles.h"
#include "io/CheckedPcd.h"
#include "io/FolderFiles.h"
#include "io/PcdFolderSequence.h"
#include "runtime/Pipeline.h"
#include "sim/SceneLoader.h"
#include "sim/SimulatedSource.h"

namespace lasergrasp::core {

namespace {

/// Objects with fewer visible pixels are not scored (a sliver at the image edge).
constexpr int kMinObjectPixels = 50;
/// A cluster counts as part of an object when at least this share of its pixels lie on it, and
/// an object counts as covered by a cluster when this share of its pixels do.
constexpr double kMajority = 0.5;

/// The colour image with each cluster tinted in its own colour and the ground-truth objects
/// outlined in white.
void saveOverlay(const std::string& path, const LabelledScene& scene, const cv::Mat& clusters) {
    static const cv::Vec3b palette[] = {{230, 25, 75},  {60, 180, 75},  {255, 225, 25},
                                        {0, 130, 200},  {245, 130, 48}, {145, 30, 180},
                                        {70, 240, 240}, {240, 50, 230}};
    cv::Mat image = scene.frame.color.clone();
    for (int v = 0; v < image.rows; ++v) {
        for (int u = 0; u < image.cols; ++u) {
            const int c = clusters.at<int>(v, u);
            if (c > 0)
                image.at<cv::Vec3b>(v, u) =
                    0.4 * image.at<cv::Vec3b>(v, u) + 0.6 * palette[(c - 1) % 8];
        }
    }
    cv::Mat edges;
    cv::Mat ids8;
    scene.objectIds.convertTo(ids8, CV_8U);
    cv::Canny(ids8, edges, 0.5, 1.0);
    image.setTo(cv::Scalar(255, 255, 255), edges);
    if (!cv::imwrite(path, image)) throw std::runtime_error(path + ": cannot write the file");
}

/// Pixel counts of every (object, cluster) pair and of each alone.
struct Overlap {
    std::map<int, long> object, cluster;
    std::map<std::pair<int, int>, long> both;
};

Overlap overlap(const cv::Mat& objectIds, const cv::Mat& clusters) {
    Overlap o;
    for (int v = 0; v < objectIds.rows; ++v) {
        for (int u = 0; u < objectIds.cols; ++u) {
            const int g = objectIds.at<int>(v, u), c = clusters.at<int>(v, u);
            if (g > 0) ++o.object[g];
            if (c > 0) ++o.cluster[c];
            if (g > 0 && c > 0) ++o.both[{g, c}];
        }
    }
    return o;
}

/// The figures of one scene.
struct SceneScore {
    nlohmann::json ious = nlohmann::json::object();  ///< best IoU per object id
    double iouSum = 0;
    int objects = 0, over = 0, under = 0;
};

long pixelsOf(const Overlap& o, int object, int cluster) {
    const auto it = o.both.find({object, cluster});
    return it == o.both.end() ? 0 : it->second;
}

/// Best IoU per object, objects with two clusters mostly on them (over-segmented) and clusters
/// holding most of two objects (under-segmented).
SceneScore scoreScene(const Overlap& o) {
    SceneScore score;
    for (const auto& [g, pixels] : o.object) {
        if (pixels < kMinObjectPixels) continue;
        double best = 0;
        int inside = 0;  // clusters lying mostly on this object
        for (const auto& [c, clusterPixels] : o.cluster) {
            const long both = pixelsOf(o, g, c);
            best = std::max(best, double(both) / double(pixels + clusterPixels - both));
            inside += both >= kMajority * clusterPixels ? 1 : 0;
        }
        score.ious[std::to_string(g)] = best;
        score.iouSum += best;
        ++score.objects;
        score.over += inside >= 2 ? 1 : 0;
    }
    for (const auto& [c, clusterPixels] : o.cluster) {
        int covered = 0;  // objects this cluster holds most of
        for (const auto& [g, pixels] : o.object) {
            covered += pixels >= kMinObjectPixels && pixelsOf(o, g, c) >= kMajority * pixels;
        }
        score.under += covered >= 2 ? 1 : 0;
    }
    return score;
}

/// The majority ground-truth object of a cluster (0 when none holds half its pixels).
int majorityObject(const Overlap& o, int cluster) {
    const auto total = o.cluster.find(cluster);
    if (total == o.cluster.end()) return 0;
    for (const auto& [pair, count] : o.both) {
        if (pair.second == cluster && count >= kMajority * total->second) return pair.first;
    }
    return 0;
}

/// Sums of the scores of a set of scenes (all of them, or one category's).
struct ScoreTotals {
    int scenes = 0, objects = 0, clusters = 0, over = 0, under = 0;
    double iouSum = 0.0;

    void add(const SceneScore& score, int clusterCount) {
        ++scenes;
        iouSum += score.iouSum;
        objects += score.objects;
        clusters += clusterCount;
        over += score.over;
        under += score.under;
    }
    nlohmann::json toJson() const {
        return {{"scenes", scenes},       {"mean_iou", objects ? iouSum / objects : 0.0},
                {"objects", objects},     {"clusters", clusters},
                {"over_segmented", over}, {"under_segmented", under}};
    }
};

}  // namespace

std::string mosdCategory(const std::string& sceneName) {
    // The OSD authors' split (mOSD README): learn 0-16 boxes, 17-24 stacked, 25-32 occluded,
    // 33-44 cylinders; test 0-15 boxes, 16-23 stacked, 24-30 occluded, 31-42 cylinders,
    // 43-54 mixed, 55-65 complex.
    struct Range {
        int last;
        const char* name;
    };
    static const std::vector<Range> learn = {
        {16, "boxes"}, {24, "stacked"}, {32, "occluded"}, {44, "cylinders"}};
    static const std::vector<Range> test = {{15, "boxes"},     {23, "stacked"}, {30, "occluded"},
                                            {42, "cylinders"}, {54, "mixed"},   {65, "complex"}};
    for (const auto& [prefix, ranges] :
         {std::pair{std::string("learn"), &learn}, std::pair{std::string("test"), &test}}) {
        if (sceneName.rfind(prefix, 0) != 0 || sceneName.size() == prefix.size()) continue;
        const std::string digits = sceneName.substr(prefix.size());
        if (digits.find_first_not_of("0123456789") != std::string::npos) continue;
        const int index = std::stoi(digits);
        for (const auto& range : *ranges) {
            if (index <= range.last) return range.name;
        }
    }
    return "other";
}

namespace {

/// Accumulates the per-scene and overall figures.
class SegmentationScorer {
public:
    SegmentationScorer(const ParameterSet& params, std::string imagesDir)
        : params_(params), segmenter_(params), imagesDir_(std::move(imagesDir)) {}

    /// Segments one scene, scores it under its mOSD category, and returns its segmentation.
    TabletopSegmentation add(const LabelledScene& scene) {
        const auto start = std::chrono::steady_clock::now();
        TabletopSegmentation s = segmenter_.segment(scene.frame);
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        ms_.push_back(ms);
        for (const auto& t : s.timings) stageMs_[t.stage].push_back(t.ms);
        const cv::Mat clusters = clusterLabelImage(scene.frame, s, params_);
        if (!imagesDir_.empty())
            saveOverlay(imagesDir_ + "/" + scene.name + ".png", scene, clusters);
        const SceneScore score = scoreScene(overlap(scene.objectIds, clusters));
        const std::string category = mosdCategory(scene.name);
        all_.add(score, int(s.clusters.size()));
        categories_[category].add(score, int(s.clusters.size()));
        nlohmann::json clusterPoints = nlohmann::json::array();
        for (const auto& c : s.clusters) clusterPoints.push_back(c.points);
        scenes_.push_back({{"name", scene.name},
                           {"category", category},
                           {"cluster_points", clusterPoints},
                           {"objects", score.objects},
                           {"clusters", s.clusters.size()},
                           {"mean_iou", score.objects ? score.iouSum / score.objects : 0.0},
                           {"iou_by_object", score.ious},
                           {"over_segmented", score.over},
                           {"under_segmented", score.under},
                           {"ms", ms},
                           {"status", s.status}});
        return s;
    }

    /// A scene that could not be scored (unreadable, not organized): reported, not fatal.
    void fail(const std::string& name, const std::string& error) {
        failed_.push_back({{"name", name}, {"error", error}});
    }

    /// The report; `extra` entries are added to "overall".
    nlohmann::json report(const nlohmann::json& extra = nlohmann::json::object()) const {
        nlohmann::json stages = nlohmann::json::object();
        for (const auto& [stage, values] : stageMs_) stages[stage] = percentile(values, 50);
        nlohmann::json overall = all_.toJson();
        overall["ms_per_frame_p50"] = percentile(ms_, 50);
        overall["ms_per_frame_p95"] = percentile(ms_, 95);
        overall["failed_scenes"] = failed_.size();
        overall.update(extra);
        nlohmann::json categories = nlohmann::json::object();
        for (const auto& [name, totals] : categories_) categories[name] = totals.toJson();
        return {{"overall", overall},
                {"categories", categories},
                {"scenes", scenes_},
                {"failed_scenes", failed_},
                {"stages_ms_p50", stages}};
    }

private:
    ParameterSet params_;
    TabletopSegmenter segmenter_;
    std::string imagesDir_;
    std::vector<double> ms_;
    std::map<std::string, std::vector<double>> stageMs_;
    nlohmann::json scenes_ = nlohmann::json::array();
    nlohmann::json failed_ = nlohmann::json::array();
    ScoreTotals all_;
    std::map<std::string, ScoreTotals> categories_;
};

/// Locked frames and how many of them Eq. (1) got right.
struct DeterminationCount {
    int locked = 0, correct = 0, aims = 0;
};

/// Aims the laser at every object of a simulated scene in turn and checks each locked frame.
void countDeterminations(SimulatedSource& source, const GroundTruth& reference,
                         const ParameterSet& params, int framesPerAim, cv::RNG& rng,
                         DeterminationCount& count) {
    Pipeline pipeline(params);
    for (const auto& object : reference.objects) {
        const auto interior = interiorPixels(reference, object.id);
        if (interior.size() < 20) continue;
        ++count.aims;
        pipeline.resetTracking();  // a fresh lock for every aim
        source.aimLaserAt(interior[std::size_t(rng.uniform(0, int(interior.size())))]);
        for (int f = 0; f < framesPerAim; ++f) {
            const auto simulated = source.grabWithTruth();
            if (!simulated) throw std::runtime_error("the simulation stopped");
            const auto shared = std::make_shared<const Frame>(simulated->frame);
            const FrameResult r = pipeline.process(shared);
            if (!r.lock.locked) continue;
            ++count.locked;
            if (!r.determination.found()) continue;
            cv::Mat ids;
            simulated->truth.labels.convertTo(ids, CV_32S);
            const int chosen =
                majorityObjectOf(ids, clusterLabelImage(*shared, *r.segmentation, params),
                                 r.determination.cluster + 1);
            count.correct += chosen != 0 && chosen == simulated->truth.laser.hitObjectId ? 1 : 0;
        }
    }
}

}  // namespace

int majorityObjectOf(const cv::Mat& objectIds, const cv::Mat& clusterLabels, int cluster) {
    return majorityObject(overlap(objectIds, clusterLabels), cluster);
}

LabelledScene loadMosdScene(const std::string& pcdPath) {
    // The checked reader: PCL's own crashes on some broken files (io/CheckedPcd.h).
    PcdRequirements need;
    need.rgb = true;
    need.allowCompressed = true;  // mOSD is binary_compressed
    const pcl::PCLPointCloud2 blob = readPcdChecked(pcdPath, need);
    LabelledScene scene;
    scene.name = std::filesystem::path(pcdPath).stem().string();
    scene.frame = frameFromOrganizedCloud(blob, pcdPath);  // SourceError is a runtime_error
    pcl::PointCloud<pcl::PointXYZL> labels;
    pcl::fromPCLPointCloud2(blob, labels);
    const cv::Mat& depth = scene.frame.depth;
    scene.objectIds.create(depth.size(), CV_32SC1);
    for (int v = 0; v < depth.rows; ++v) {
        for (int u = 0; u < depth.cols; ++u) {
            const std::uint32_t label = labels.at(u, v).label;
            const bool valid = std::isfinite(depth.at<float>(v, u));
            scene.objectIds.at<int>(v, u) = valid && label >= 20 ? int(label / 10) : 0;
        }
    }
    return scene;
}

std::vector<std::string> mosdScenePaths(const std::string& folder) {
    std::vector<std::string> paths;
    for (const auto& file : sortedFiles(folder, isPcdFile)) paths.push_back(file.string());
    if (paths.empty()) throw std::runtime_error(folder + ": no .pcd scenes in the folder");
    return paths;
}

std::string runMosdSegmentationEvaluation(const std::vector<std::string>& pcdPaths,
                                          const ParameterSet& params,
                                          const std::string& imagesDir) {
    SegmentationScorer scorer(params, imagesDir);
    for (const auto& path : pcdPaths) {
        std::optional<LabelledScene> scene;
        try {
            scene = loadMosdScene(path);
        } catch (const std::exception& e) {
            scorer.fail(std::filesystem::path(path).stem().string(), e.what());
            continue;
        }
        scorer.add(*scene);
    }
    return scorer.report().dump(2);
}

std::string runSimSegmentationEvaluation(const SimSegmentationOptions& options,
                                         const ParameterSet& params) {
    SegmentationScorer scorer(params, options.imagesDir);
    DeterminationCount count;
    cv::RNG rng(options.seed * 31 + 7);
    for (int i = 0; i < options.scenes; ++i) {
        ParameterSet sceneParams = params;
        sceneParams.set(param::sim_seed,
                        int((options.seed * 1000 + std::uint64_t(i)) % 1000000000));
        SimulatedSource source(randomTabletopScene(options.seed * 1000 + std::uint64_t(i)),
                               sceneParams, false);
        const auto reference = source.grabWithTruth();
        if (!reference) throw std::runtime_error("the simulation gave no frame");
        LabelledScene scene;
        scene.name = "random-" + std::to_string(options.seed * 1000 + std::uint64_t(i));
        scene.frame = reference->frame;
        reference->truth.labels.convertTo(scene.objectIds, CV_32S);
        scorer.add(scene);
        countDeterminations(source, reference->truth, sceneParams, options.framesPerAim, rng,
                            count);
    }
    const nlohmann::json determination = {
        {"aims", count.aims},
        {"locked_frames", count.locked},
        {"correct", count.correct},
        {"accuracy", count.locked ? double(count.correct) / count.locked : 0.0}};
    return scorer.report({{"determination", determination}}).dump(2);
}

}  // namespace lasergrasp::core
