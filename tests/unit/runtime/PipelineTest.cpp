#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "runtime/Pipeline.h"
#include "sim/SceneLoader.h"
#include "sim/SimulatedSource.h"

using namespace lasergrasp::core;

namespace {

FramePtr makeFrame(float depth) {
    Frame f;
    f.color = cv::Mat(480, 640, CV_8UC3, cv::Scalar(10, 20, 30));
    f.depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(depth));
    return std::make_shared<const Frame>(std::move(f));
}

double stageMs(const FrameResult& r, const std::string& stage) {
    for (const auto& t : r.timings) {
        if (t.stage == stage) return t.ms;
    }
    return -1.0;
}

/// Runs the pipeline on `frames` simulated demo frames with the laser aimed at `pixel`; `last`
/// receives the last frame with its ground truth.
FrameResult runAimed(Pipeline& pipeline, std::optional<cv::Point2f> pixel, int frames,
                     std::optional<SimulatedFrame>* last = nullptr) {
    ParameterSet params;
    params.set(param::sim_laser_enabled, pixel.has_value());
    SimulatedSource source(demoScene(), params, false);
    if (pixel) source.aimLaserAt(*pixel);
    FrameResult result;
    for (int i = 0; i < frames; ++i) {
        std::optional<SimulatedFrame> simulated = source.grabWithTruth();
        result = pipeline.process(std::make_shared<const Frame>(simulated->frame));
        if (last) *last = std::move(simulated);
    }
    return result;
}

cv::Point2f boxCentreOf(ObjectKind kind) {
    SimulatedSource source(demoScene(), ParameterSet(), false);
    const auto frame = source.grabWithTruth();
    for (const auto& o : frame->truth.objects) {
        if (o.kind == kind) return {o.box.x + o.box.width / 2.0f, o.box.y + o.box.height / 2.0f};
    }
    return {};
}

}  // namespace

TEST(Pipeline, BuildsTheDisplayCloudAtTheConfiguredStride) {
    ParameterSet params;
    params.set(param::cloud_display_stride, 2);
    Pipeline pipeline(params);
    const FrameResult r = pipeline.process(makeFrame(1.0f));
    ASSERT_TRUE(r.ok()) << r.error;
    ASSERT_TRUE(r.cloud);
    EXPECT_EQ(r.cloud->width, 320u);
    EXPECT_EQ(r.cloud->height, 240u);
    for (const char* stage :
         {"preprocess", "laser", "segmentation", "lock", "determination", "cloud"}) {
        EXPECT_GE(stageMs(r, stage), 0.0) << stage << " was not timed";
    }
}

TEST(Pipeline, AllNanDepthIsAClearStateNotAnError) {
    Pipeline pipeline;
    const FrameResult r = pipeline.process(makeFrame(std::numeric_limits<float>::quiet_NaN()));
    EXPECT_TRUE(r.ok());
    EXPECT_EQ(r.status, "no valid depth in this frame");
    ASSERT_TRUE(r.segmentation);
    EXPECT_EQ(r.segmentation->status, "no valid depth in the working range");
}

TEST(Pipeline, InvalidFrameIsAnErrorWithAMessage) {
    Pipeline pipeline;
    const FrameResult r = pipeline.process(std::make_shared<const Frame>(Frame{}));
    EXPECT_FALSE(r.ok());
    EXPECT_NE(r.error.find("no colour image"), std::string::npos);
    EXPECT_FALSE(pipeline.process(nullptr).ok());
}

TEST(Pipeline, AColourOnlyFrameRunsThe2dStagesAndSaysTheRestIsOff) {
    SimulatedSource source(demoScene(), ParameterSet(), false);
    source.aimLaserAt(boxCentreOf(ObjectKind::Orange));
    Frame colourOnly = source.grabWithTruth()->frame;
    colourOnly.depth = cv::Mat();
    Pipeline pipeline;
    const FrameResult r = pipeline.process(std::make_shared<const Frame>(colourOnly));
    ASSERT_TRUE(r.ok()) << r.error;
    EXPECT_EQ(r.status.rfind(kNoDepthStatus, 0), 0u) << r.status;
    EXPECT_TRUE(r.detections.laser.has_value()) << "the laser stage runs on colour alone";
    EXPECT_TRUE(r.detections.objects.empty()) << "no depth proposals without depth";
    EXPECT_FALSE(r.determination.found());
    EXPECT_EQ(r.pose, nullptr);
    ASSERT_TRUE(r.cloud);
    EXPECT_TRUE(r.cloud->empty());
}

TEST(Pipeline, LocksTheObjectUnderTheLaserAfterTheDwell) {
    Pipeline pipeline;
    std::optional<SimulatedFrame> last;
    const FrameResult r = runAimed(pipeline, boxCentreOf(ObjectKind::Orange), 8, &last);
    ASSERT_TRUE(last);
    ASSERT_TRUE(r.lock.locked) << r.status;
    EXPECT_EQ(r.status.rfind("locked: object", 0), 0u) << r.status;
    const ObjectTruth* orange = nullptr;
    for (const auto& o : last->truth.objects) orange = o.kind == ObjectKind::Orange ? &o : orange;
    ASSERT_NE(orange, nullptr);
    const cv::Rect2f truth(orange->box);
    const double iou = (r.lock.target->box & truth).area() / (r.lock.target->box | truth).area();
    EXPECT_GT(iou, 0.6) << "locked box " << r.lock.target->box << " vs orange " << truth;
    // Eq. (1) picks the orange's cluster: its centroid projects into the orange's true box.
    ASSERT_TRUE(r.determination.found()) << r.determination.status;
    const auto& cluster = r.segmentation->clusters.at(std::size_t(r.determination.cluster));
    const Eigen::Vector2d centroid =
        last->frame.intrinsics.project(cluster.centroid.cast<double>());
    EXPECT_TRUE(truth.contains(cv::Point2f(float(centroid.x()), float(centroid.y()))))
        << "centroid at " << centroid.transpose() << ", orange " << truth;
    EXPECT_EQ(r.determination.status.rfind("object: cluster", 0), 0u) << r.determination.status;
}

TEST(Pipeline, TheLearnedLaserDetectorLocksTooAndIsChosenByItsParameter) {
    ParameterSet params;
    params.set(param::vision_laser_detector, std::string("learned"));
    Pipeline pipeline(params);
    std::optional<SimulatedFrame> last;
    // The cup: a red dot on the orange, whose red is clipped already, is the learned detector's
    // weak case (docs/results.md).
    const FrameResult r = runAimed(pipeline, boxCentreOf(ObjectKind::Cup), 8, &last);
    ASSERT_TRUE(r.detections.laser) << r.status;
    EXPECT_EQ(r.detections.laser->source, "laser-learned");
    EXPECT_LT(cv::norm(r.detections.laser->centre() - last->truth.laser.pixel), 2.0);
    EXPECT_TRUE(r.lock.locked) << r.status;
    params.set(param::vision_laser_learned_model, std::string("/nonexistent/model.json"));
    EXPECT_THROW(pipeline.setParameters(params), std::runtime_error)
        << "a missing model is refused with its reason, as a missing weights file is";
}

TEST(Pipeline, ALockSurvivesParameterChangesThatAreNotTheLocksOwn) {
    ParameterSet params;
    SimulatedSource source(demoScene(), params, false);
    source.aimLaserAt(boxCentreOf(ObjectKind::Orange));
    Pipeline pipeline(params);
    auto step = [&] { return pipeline.process(std::make_shared<const Frame>(*source.grab())); };
    for (int i = 0; i < 6; ++i) step();
    ASSERT_TRUE(step().lock.locked);
    params.set(param::cloud_outlier_stddev, 2.0);
    pipeline.setParameters(params);
    EXPECT_TRUE(step().lock.locked) << "a cloud filter change dropped the lock";
    params.set(param::vision_lock_dwell_frames, 5);
    pipeline.setParameters(params);
    EXPECT_FALSE(step().lock.locked) << "the lock's own parameters start a new lock";
    for (int i = 0; i < 6; ++i) step();
    ASSERT_TRUE(step().lock.locked);
    pipeline.resetTracking();
    EXPECT_FALSE(step().lock.locked);
}

TEST(Pipeline, SaysWhereTheLaserIsWhenNothingLocks) {
    Pipeline onTable;
    const FrameResult table = runAimed(onTable, cv::Point2f(600, 450), 6);
    EXPECT_EQ(table.status, "laser on the table");
    EXPECT_FALSE(table.determination.found());
    EXPECT_EQ(table.determination.status, "no object locked");
    Pipeline off;
    const FrameResult r = runAimed(off, std::nullopt, 3);
    EXPECT_EQ(r.status, "no laser");
    EXPECT_FALSE(r.detections.laser);
}

TEST(Pipeline, AMissingModelIsReportedAndDepthProposalsTakeOver) {
    ParameterSet params;
    params.set(param::vision_objects_source, std::string("cnn"));
    params.set(param::vision_cnn_model_config, std::string("/nonexistent/model.json"));
    Pipeline pipeline(params);
    EXPECT_FALSE(pipeline.usesCnn());
    EXPECT_NE(pipeline.cnnError().find("/nonexistent/model.json"), std::string::npos)
        << pipeline.cnnError();
    const FrameResult r = runAimed(pipeline, boxCentreOf(ObjectKind::Ball), 6);
    EXPECT_TRUE(r.lock.locked) << r.status;
    EXPECT_NE(r.detections.status.find("CNN unavailable"), std::string::npos)
        << r.detections.status;
}

TEST(Pipeline, SegmentsTheStillDemoOnceAndKeepsItsTableAndObjectsOnTheFramesAfter) {
    ParameterSet params;
    SimulatedSource source(demoScene(), params, false);
    Pipeline pipeline(params);
    auto step = [&] { return pipeline.process(std::make_shared<const Frame>(*source.grab())); };
    const FrameResult first = step();
    ASSERT_TRUE(first.segmentation && first.segmentation->planeFound) << first.status;
    EXPECT_FALSE(first.segmentation->planeTracked);
    for (int i = 0; i < 3; ++i) {
        const FrameResult later = step();
        ASSERT_TRUE(later.segmentation->planeFound);
        EXPECT_TRUE(later.segmentation->planeTracked) << "frame " << i + 1;
        EXPECT_TRUE(later.segmentation->objectsKept) << "frame " << i + 1;
        EXPECT_EQ(later.segmentation->clusters.size(), first.segmentation->clusters.size());
        EXPECT_GT(later.segmentation->plane.head<3>().dot(first.segmentation->plane.head<3>()),
                  0.9999f);
    }
    // New parameters or a jump in the scene start from a fresh fit.
    params.set(param::cloud_outlier_stddev, 2.0);
    pipeline.setParameters(params);
    EXPECT_FALSE(step().segmentation->planeTracked);
    EXPECT_TRUE(step().segmentation->planeTracked);
    pipeline.resetTracking();
    EXPECT_FALSE(step().segmentation->planeTracked);
}
