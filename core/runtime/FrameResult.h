#pragma once

#include <memory>
#include <string>
#include <vector>

#include "cloud/CloudTypes.h"
#include "cloud/ObjectDetermination.h"
#include "cloud/TabletopSegmenter.h"
#include "common/StageTiming.h"
#include "grasp/GraspResult.h"
#include "pose/PoseStage.h"
#include "sensor/Frame.h"
#include "vision/Detection.h"
#include "vision/LockTracker.h"

namespace lasergrasp::core {

/// What the pipeline made of one frame. Immutable once published by the worker.
struct FrameResult {
    FramePtr frame;
    cv::Mat preprocessed;   ///< the detectors' input image (BGR), when pre-processing ran
    Detections detections;  ///< object boxes and the laser dot
    LockState lock;         ///< which object the laser has locked, and why (not)
    std::shared_ptr<const TabletopSegmentation> segmentation;  ///< table and clusters, if run
    ObjectDetermination determination;         ///< which cluster is the locked object (Eq. (1))
    std::shared_ptr<const PoseResult> pose;    ///< the locked object's pose, when libraries exist
    std::shared_ptr<const GraspResult> grasp;  ///< the arm and the grasp plan, when there is an arm
    CloudXYZRGBConstPtr cloud;                 ///< display cloud of the frame (may be decimated)
    std::vector<StageTiming> timings;
    double pipelineMs = 0.0;  ///< time spent in the pipeline
    double latencyMs = 0.0;   ///< from the end of grab() to publication
    /// The frame budget: the pipeline took longer than the source's frame period, so the frames
    /// that came meanwhile were dropped (the newest is taken next, never a backlog).
    bool late = false;
    std::string status;  ///< what happened, for the user ("locked: cup 0.93")
    std::string error;   ///< why the pipeline stopped on this frame; empty when it did not

    bool ok() const { return error.empty(); }
};

using FrameResultPtr = std::shared_ptr<const FrameResult>;

}  // namespace lasergrasp::core
