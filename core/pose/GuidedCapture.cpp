// GCC 12 warns (-Warray-bounds, a false positive) inside Eigen's SSE loads in umeyama(), which
// PCL's ICP instantiates here; the other registration sources say the same.
#pragma GCC diagnostic ignored "-Warray-bounds"

#include "pose/GuidedCapture.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <pcl/common/centroid.h>
#include <pcl/common/transforms.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/transformation_estimation_2D.h>

#include "cloud/ClusterPixels.h"
#include "pose/TemplateCapture.h"

namespace lasergrasp::core {

namespace {

constexpr double kDeg = M_PI / 180.0;
/// The refinement scores at most this many of a view's points: enough for a turn to the degree.
constexpr std::size_t kMaxScoredPoints = 1500;
/// The search scores this many: enough to tell turns a search step apart, few enough for
/// thousands of hypotheses per frame.
constexpr std::size_t kSearchPoints = 300;
/// Rounds of measuring every view against all the others once the capture is complete.
constexpr int kClosingRounds = 6;
/// How far from the shift that lays the centroids onto each other the search looks while the
/// turn's centre is unknown: how far a turn moves the visible part's centroid on a large
/// household object.
constexpr double kUnknownShiftSpanM = 0.03;

double median(std::vector<double> values) {
    const auto middle = values.begin() + std::ptrdiff_t(values.size() / 2);
    std::nth_element(values.begin(), middle, values.end());
    return *middle;
}

double wrapAngle(double a) {
    return std::remainder(a, 2.0 * M_PI);
}

CloudXYZRGB inFrame(const CloudXYZRGB& cloud, const Eigen::Matrix4f& transform) {
    CloudXYZRGB out;
    pcl::transformPointCloud(cloud, out, transform);
    return out;
}

/// Every n-th point, so that at most `most` remain.
CloudXYZRGB thinned(const CloudXYZRGB& cloud, std::size_t most = kMaxScoredPoints) {
    const std::size_t stride = std::max<std::size_t>(1, (cloud.size() + most - 1) / most);
    CloudXYZRGB out;
    for (std::size_t i = 0; i < cloud.size(); i += stride) out.push_back(cloud[i]);
    return out;
}

/// The centroid of `cloud` (turntable frame) on the table.
Eigen::Vector2d tableCentroid(const CloudXYZRGB& cloud) {
    Eigen::Vector4d centroid = Eigen::Vector4d::Zero();  // empty clouds leave it untouched
    pcl::compute3DCentroid(cloud, centroid);
    return centroid.head<2>();
}

/// The motions about `centre` instead of the origin: they keep their turns, and their shifts are
/// what is left (a motion (R, s) about c is s = (I - R) c).
void moveOntoCentre(std::vector<TableMotion>& motions, const Eigen::Vector2d& centre) {
    for (TableMotion& m : motions) {
        m.shiftM -= (Eigen::Matrix2d::Identity() - Eigen::Rotation2Dd(m.yawRad).matrix()) * centre;
    }
}

/// "60°": an angle for a hint, to the nearest 5 degrees (a hand turns no finer).
std::string roundDegrees(double rad) {
    const int degrees = int(std::lround(std::abs(rad) / kDeg / 5.0)) * 5;
    return std::to_string(std::max(degrees, 5)) + "\u00b0";
}

/// The highest point above the table and the farthest from the axis (turntable frame).
std::pair<double, double> extentOf(const CloudXYZRGB& cloud) {
    double height = 0.0;
    double radius = 0.0;
    for (const auto& p : cloud) {
        height = std::max(height, double(p.z));
        radius = std::max(radius, std::hypot(double(p.x), double(p.y)));
    }
    return {height, radius};
}

}  // namespace

Eigen::Isometry3d turntableFrameOnPlane(const Eigen::Vector4f& plane,
                                        const Eigen::Vector3f& centroid) {
    Eigen::Vector3d normal = plane.head<3>().cast<double>().normalized();
    double d = double(plane[3]) / plane.head<3>().cast<double>().norm();
    // The camera (the origin) is above the table, so up is the side of the plane it is on.
    if (d < 0.0) {
        normal = -normal;
        d = -d;
    }
    const Eigen::Vector3d c = centroid.cast<double>();
    Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
    frame.translation() = c - (normal.dot(c) + d) * normal;
    Eigen::Vector3d x = Eigen::Vector3d::UnitX() - normal.x() * normal;
    if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitY() - normal.y() * normal;
    x.normalize();
    frame.linear().col(0) = x;
    frame.linear().col(1) = normal.cross(x);
    frame.linear().col(2) = normal;
    return frame;
}

GuidedCaptureSettings GuidedCaptureSettings::fromParameters(const ParameterSet& p) {
    GuidedCaptureSettings s;
    s.toleranceRad = p.get(param::pose_guided_tolerance_deg) * kDeg;
    s.stillFrames = p.get(param::pose_guided_still_frames);
    s.stillM = p.get(param::pose_guided_still_m);
    s.inlierM = p.get(param::pose_guided_inlier_m);
    s.searchStepRad = p.get(param::pose_guided_search_step_deg) * kDeg;
    s.minInlierRatio = p.get(param::pose_guided_min_inlier_ratio);
    s.ambiguityMargin = p.get(param::pose_guided_ambiguity_margin);
    s.handMarginM = p.get(param::pose_guided_hand_margin_m);
    return s;
}

Eigen::Isometry3d TableMotion::matrix() const {
    return Eigen::Translation3d(shiftM.x(), shiftM.y(), 0.0) *
           Eigen::AngleAxisd(yawRad, Eigen::Vector3d::UnitZ());
}

void TurnReference::add(const CloudXYZRGB& view, const TableMotion& motion, double inlierM) {
    if (!merged_) merged_ = std::make_shared<CloudXYZRGB>();
    const CloudXYZRGB back = inFrame(view, motion.matrix().inverse().matrix().cast<float>());
    *merged_ += back;
    centroid_ = tableCentroid(*merged_);
    voxelM_ = inlierM / 2.0;
    dilate(back);
    tree_ = std::make_shared<pcl::search::KdTree<pcl::PointXYZRGB>>();
    tree_->setInputCloud(merged_);
}

void TurnReference::clear() {
    merged_.reset();
    tree_.reset();
    near_.clear();
}

namespace {

/// A voxel's key: 21 bits per axis, enough for +-3 km at 3 mm.
std::int64_t voxelKey(std::int64_t x, std::int64_t y, std::int64_t z) {
    constexpr std::int64_t kMask = (1 << 21) - 1;
    return ((x & kMask) << 42) | ((y & kMask) << 21) | (z & kMask);
}

}  // namespace

// A set of voxels dilated by one, written by hand: PCL's octrees answer "is this voxel
// occupied", not "is a point within a distance", and a k-d tree query per hypothesis is 20
// times slower than a hash lookup, which the full-circle search needs thousands of.
void TurnReference::dilate(const CloudXYZRGB& points) {
    for (const auto& p : points) {
        const auto x = std::int64_t(std::floor(p.x / voxelM_));
        const auto y = std::int64_t(std::floor(p.y / voxelM_));
        const auto z = std::int64_t(std::floor(p.z / voxelM_));
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) near_.insert(voxelKey(x + dx, y + dy, z + dz));
    }
}

bool TurnReference::isNear(const pcl::PointXYZRGB& p) const {
    return near_.count(voxelKey(std::int64_t(std::floor(p.x / voxelM_)),
                                std::int64_t(std::floor(p.y / voxelM_)),
                                std::int64_t(std::floor(p.z / voxelM_)))) > 0;
}

double TurnReference::explainedAfterUndoing(const CloudXYZRGB& view, const Eigen::Rotation2Dd& back,
                                            const Eigen::Vector2d& shift) const {
    int inliers = 0;
    for (const auto& q : view) {
        // Undoing the motion q = R p + s: p = R(-yaw) (q - s).
        const Eigen::Vector2d xy = back * (Eigen::Vector2d(q.x, q.y) - shift);
        pcl::PointXYZRGB p = q;
        p.x = float(xy.x());
        p.y = float(xy.y());
        inliers += isNear(p) ? 1 : 0;
    }
    return double(inliers) / double(view.size());
}

MeasuredTurn TurnReference::measure(const CloudXYZRGB& view, const GuidedCaptureSettings& s,
                                    double shiftSpanM, std::optional<double> expectedYawRad) const {
    if (!merged_ || merged_->empty() || view.empty()) return {};
    const CloudXYZRGB few = thinned(view, kSearchPoints);
    const Eigen::Vector2d viewCentroid = tableCentroid(few);
    struct Hypothesis {
        double yaw = 0.0;
        Eigen::Vector2d shift = Eigen::Vector2d::Zero();
        double explained = -1.0;
    };
    std::vector<Hypothesis> bestPerTurn;
    const int turns = std::max(1, int(std::lround(2.0 * M_PI / s.searchStepRad)));
    const int span = int(std::ceil(shiftSpanM / s.inlierM));
    for (int t = 0; t < turns; ++t) {
        Hypothesis top;
        top.yaw = wrapAngle(2.0 * M_PI * t / turns);
        const Eigen::Rotation2Dd turn(top.yaw);
        const Eigen::Rotation2Dd back(-top.yaw);
        // A turn about the axis when the span is 0 (the axis is known); otherwise around the
        // shift laying the centroids onto each other, only roughly the turn's, as the visible
        // part of a turned object has its centroid elsewhere on the object.
        const Eigen::Vector2d base =
            span == 0 ? Eigen::Vector2d::Zero() : Eigen::Vector2d(viewCentroid - turn * centroid_);
        for (int cx = -span; cx <= span; ++cx) {
            for (int cy = -span; cy <= span; ++cy) {
                const Eigen::Vector2d shift = base + s.inlierM * Eigen::Vector2d(cx, cy);
                const double explained = explainedAfterUndoing(few, back, shift);
                if (explained > top.explained) {
                    top.explained = explained;
                    top.shift = shift;
                }
            }
        }
        bestPerTurn.push_back(top);
    }
    const double most =
        std::max_element(bestPerTurn.begin(), bestPerTurn.end(), [](const auto& a, const auto& b) {
            return a.explained < b.explained;
        })->explained;
    // Of the peaks that explain nearly the most, the one nearest where the object was seen
    // last: a banana turned by half a turn looks much like itself, but did not jump there.
    // Peaks, not turns: the turns beside a peak explain nearly as much, and the one of them
    // nearest the last turn would hold the measurement back towards it.
    const Hypothesis* chosen = nullptr;
    const std::size_t n = bestPerTurn.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Hypothesis& h = bestPerTurn[i];
        const bool peak = h.explained >= bestPerTurn[(i + n - 1) % n].explained &&
                          h.explained >= bestPerTurn[(i + 1) % n].explained;
        if (!peak || h.explained < most - s.ambiguityMargin) continue;
        const auto distance = [&](const Hypothesis& x) {
            return std::abs(wrapAngle(x.yaw - expectedYawRad.value_or(0.0)));
        };
        const bool better = !chosen || (expectedYawRad ? distance(h) < distance(*chosen)
                                                       : h.explained > chosen->explained);
        if (better) chosen = &h;
    }
    return refine(view, TableMotion{chosen->yaw, chosen->shift}, s);
}

MeasuredTurn TurnReference::refine(const CloudXYZRGB& view, const TableMotion& seed,
                                   const GuidedCaptureSettings& s) const {
    const auto points = std::make_shared<CloudXYZRGB>(thinned(view));
    const Eigen::Matrix4f undo = seed.matrix().inverse().matrix().cast<float>();
    const Fit seedFit = fitOf(inFrame(*points, undo), s.inlierM);
    pcl::IterativeClosestPoint<pcl::PointXYZRGB, pcl::PointXYZRGB> icp;
    icp.setTransformationEstimation(
        std::make_shared<
            pcl::registration::TransformationEstimation2D<pcl::PointXYZRGB, pcl::PointXYZRGB>>());
    icp.setInputSource(points);
    icp.setInputTarget(merged_);
    icp.setSearchMethodTarget(tree_, true);  // built once per view added, not per frame
    icp.setMaxCorrespondenceDistance(2.0 * s.inlierM);
    icp.setMaximumIterations(20);
    CloudXYZRGB aligned;
    icp.align(aligned, undo);
    if (!icp.hasConverged()) return {seed, seedFit.inlierRatio};
    // Again with only the pairs nearer than half the inlier distance: the wide pass pulls the
    // view towards surfaces the other views saw and it does not, by a degree or so.
    const Eigen::Matrix4f wide = icp.getFinalTransformation();
    icp.setMaxCorrespondenceDistance(0.5 * s.inlierM);
    icp.align(aligned, wide);
    const Fit refined = fitOf(aligned, s.inlierM);
    if (!icp.hasConverged() || refined.closeness < seedFit.closeness)
        return {seed, seedFit.inlierRatio};
    const Eigen::Matrix4d motion = icp.getFinalTransformation().cast<double>().inverse();
    MeasuredTurn turn;
    turn.motion.yawRad = std::atan2(motion(1, 0), motion(0, 0));
    turn.motion.shiftM = motion.block<2, 1>(0, 3);
    turn.inlierRatio = refined.inlierRatio;
    return turn;
}

TurnReference::Fit TurnReference::fitOf(const CloudXYZRGB& moved, double inlierM) const {
    std::vector<int> index(1);
    std::vector<float> squared(1);
    Fit fit;
    for (const auto& p : moved) {
        if (tree_->nearestKSearch(p, 1, index, squared) != 1) continue;
        const double share = double(squared[0]) / (inlierM * inlierM);
        if (share > 1.0) continue;
        fit.inlierRatio += 1.0;
        fit.closeness += 1.0 - share;
    }
    fit.inlierRatio /= double(moved.size());
    fit.closeness /= double(moved.size());
    return fit;
}

std::optional<Eigen::Vector2d> turnCentre(const std::vector<TableMotion>& motions) {
    double turned = 0.0;
    Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
    Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
    for (const TableMotion& m : motions) {
        const Eigen::Matrix2d a =
            Eigen::Matrix2d::Identity() - Eigen::Rotation2Dd(m.yawRad).matrix();
        normal += a.transpose() * a;
        rhs += a.transpose() * m.shiftM;
        turned += std::abs(m.yawRad);
    }
    if (turned < 10.0 * kDeg) return std::nullopt;
    return normal.ldlt().solve(rhs);
}

double GuidedCaptureState::targetYawRad(int i) const {
    return (direction < 0 ? -1.0 : 1.0) * 2.0 * M_PI * i / std::max(k, 1);
}

GuidedCapture::GuidedCapture(std::string name, ObjectKind kind, int k, const ParameterSet& params,
                             std::optional<cv::Point> objectPixel)
    : name_(std::move(name)),
      kind_(kind),
      params_(params),
      settings_(GuidedCaptureSettings::fromParameters(params)),
      objectPixel_(objectPixel) {
    state_.k = k > 0 ? k : params.get(param::pose_capture_k);
    state_.hint = "put the object on the table in view";
}

const GuidedCaptureState& GuidedCapture::update(const Frame& frame) {
    return update(frame, TabletopSegmenter(params_).segment(frame));
}

const GuidedCaptureState& GuidedCapture::update(const Frame& frame,
                                                const TabletopSegmentation& segmentation) {
    state_.capturedNow = false;
    state_.objectBox = {};
    if (state_.done) return state_;
    if (!segmentation.planeFound) {
        state_.hint = "no table in view (" + segmentation.status + ")";
        restartStillness();
        return state_;
    }
    const int cluster = findObject(segmentation);
    if (cluster < 0) {
        state_.hint = cameraFromTurntable_ ? "the object is not where it stood: put it back"
                                           : "no object on the table";
        restartStillness();
        return state_;
    }
    state_.objectBox = segmentation.clusters[std::size_t(cluster)].box;
    if (cameraFromTurntable_)
        followObject(frame, segmentation, cluster);
    else
        beginOnObject(frame, segmentation, cluster);
    return state_;
}

int GuidedCapture::findObject(const TabletopSegmentation& segmentation) const {
    if (cameraFromTurntable_) {
        return clusterOnAxis(segmentation, *cameraFromTurntable_,
                             params_.get(param::pose_capture_max_axis_distance_m));
    }
    if (!objectPixel_) return segmentation.clusters.empty() ? -1 : 0;  // largest first
    for (std::size_t i = 0; i < segmentation.clusters.size(); ++i) {
        if (segmentation.clusters[i].box.contains(*objectPixel_)) return int(i);
    }
    return -1;
}

void GuidedCapture::beginOnObject(const Frame& frame, const TabletopSegmentation& segmentation,
                                  int cluster) {
    const ObjectCluster& object = segmentation.clusters[std::size_t(cluster)];
    if (!stillSince(object.centroid) || stillCount_ < settings_.stillFrames) {
        state_.hint = "hold the object still for the first view";
        return;
    }
    cameraFromTurntable_ = turntableFrameOnPlane(segmentation.plane, object.centroid);
    takeView(frame, segmentation, cluster, TableMotion{});
}

void GuidedCapture::followObject(const Frame& frame, const TabletopSegmentation& segmentation,
                                 int cluster) {
    const ObjectCluster& object = segmentation.clusters[std::size_t(cluster)];
    if (handInView(inTurntableFrame(*object.cloud))) {
        state_.hint = "hand in view: waiting for it to leave";
        restartStillness();
        return;
    }
    const CloudXYZRGB points =
        inTurntableFrame(*clusterPointsAtFullResolution(frame, segmentation, cluster, params_));
    // Until a turn has placed the centre, the frame's axis stands under the first view's
    // visible centroid, not where the object turns: shifts are searched around the centroids.
    const MeasuredTurn turn = reference_.measure(
        points, settings_, centreKnown_ ? 0.0 : kUnknownShiftSpanM, state_.currentYawRad);
    if (turn.inlierRatio < settings_.minInlierRatio) {
        state_.hint = "cannot follow the turn: turn the object back a little";
        restartStillness();
        return;
    }
    const double step = 2.0 * M_PI / state_.k;
    const double last = state_.capturedYawsRad.back();
    // While the object stands still, its turn is the median of the turns measured since: one
    // frame's measurement jitters by a degree or two. On a lazy Susan the centroid of an
    // object on the axis hardly moves, so a turn away from that median starts again too.
    const double measured = last + wrapAngle(turn.motion.yawRad - last);
    const bool turned =
        !stillTurns_.empty() && std::abs(measured - median(stillTurns_)) > settings_.toleranceRad;
    if (!stillSince(object.centroid) || turned) {
        stillTurns_.clear();
        stillCount_ = 0;
    }
    stillTurns_.push_back(measured);
    const bool steady = stillCount_ >= settings_.stillFrames;
    const double delta = median(stillTurns_) - last;
    state_.currentYawRad = last + delta;
    if (state_.direction == 0 && std::abs(delta) > settings_.toleranceRad)
        state_.direction = delta > 0.0 ? 1 : -1;
    // Towards the ring's next target, not one step past the last view: a view taken a few
    // degrees early or late does not move the targets after it.
    const double remaining =
        state_.direction == 0
            ? step - std::abs(delta)
            : state_.direction * (state_.targetYawRad(int(views_.size())) - *state_.currentYawRad);
    if (remaining > settings_.toleranceRad) {
        state_.hint = "turn about " + roundDegrees(remaining) + " more" +
                      (state_.direction == 0 ? " (either way)" : "");
    } else if (remaining < -settings_.toleranceRad) {
        state_.hint = "too far: back " + roundDegrees(remaining);
    } else if (!steady) {
        state_.hint = "hold still";
    } else {
        TableMotion motion = turn.motion;
        motion.yawRad = last + delta;
        takeView(frame, segmentation, cluster, motion);
    }
}

bool GuidedCapture::handInView(const CloudXYZRGB& cluster) const {
    const auto [height, radius] = extentOf(cluster);
    return height > heightM_ + settings_.handMarginM || radius > radiusM_ + settings_.handMarginM;
}

void GuidedCapture::restartStillness() {
    stillCount_ = 0;
    stillTurns_.clear();
    lastCentroid_.reset();
}

bool GuidedCapture::stillSince(const Eigen::Vector3f& centroid) {
    const bool still = lastCentroid_ && (centroid - *lastCentroid_).norm() <= settings_.stillM;
    stillCount_ = still ? stillCount_ + 1 : 0;
    lastCentroid_ = centroid;
    return still;
}

CloudXYZRGB GuidedCapture::inTurntableFrame(const CloudXYZRGB& cloud) const {
    return inFrame(cloud, cameraFromTurntable_->inverse().matrix().cast<float>());
}

void GuidedCapture::takeView(const Frame& frame, const TabletopSegmentation& segmentation,
                             int cluster, const TableMotion& motion) {
    views_.push_back(
        makeView(frame, segmentation, cluster, int(views_.size()), motion.yawRad, params_));
    motions_.push_back(motion);
    recentre();
    state_.capturedNow = true;
    state_.done = int(views_.size()) == state_.k;
    restartStillness();
    const std::string taken =
        "took view " + std::to_string(views_.size()) + " of " + std::to_string(state_.k);
    state_.hint = state_.done
                      ? taken + "; all views taken"
                      : taken + "; turn about " + roundDegrees(2.0 * M_PI / state_.k) + " more";
}

void GuidedCapture::recentre() {
    centreKnown_ = false;
    if (const auto centre = turnCentre(motions_)) {
        centreKnown_ = true;
        *cameraFromTurntable_ =
            *cameraFromTurntable_ * Eigen::Translation3d(centre->x(), centre->y(), 0.0);
        moveOntoCentre(motions_, *centre);
    }
    reference_.clear();
    state_.capturedYawsRad.clear();
    heightM_ = radiusM_ = 0.0;
    for (std::size_t i = 0; i < views_.size(); ++i) {
        const CloudXYZRGB points = inTurntableFrame(*views_[i].cloud);
        reference_.add(points, motions_[i], settings_.inlierM);
        state_.capturedYawsRad.push_back(motions_[i].yawRad);
        const auto [height, radius] = extentOf(points);
        heightM_ = std::max(heightM_, height);
        radiusM_ = std::max(radiusM_, radius);
    }
}

void GuidedCapture::retakeFrom(int index) {
    if (index < 1 || std::size_t(index) >= views_.size()) return;
    views_.resize(std::size_t(index));
    motions_.resize(std::size_t(index));
    recentre();
    if (index == 1) state_.direction = 0;
    state_.done = false;
    restartStillness();
    state_.hint = "turn the object back to view " + std::to_string(index) + " and on again";
}

GuidedCapture::ClosedLoop GuidedCapture::closedLoopMotions() const {
    ClosedLoop loop{motions_, Eigen::Vector2d::Zero()};
    std::vector<CloudXYZRGB> points;
    for (const TemplateView& view : views_) points.push_back(inTurntableFrame(*view.cloud));
    for (int round = 0; round < kClosingRounds; ++round) {
        for (std::size_t i = 1; i < loop.motions.size(); ++i) {
            TurnReference others;
            for (std::size_t j = 0; j < loop.motions.size(); ++j) {
                if (j != i) others.add(points[j], loop.motions[j], settings_.inlierM);
            }
            MeasuredTurn turn = others.measure(points[i], settings_, 0.0, loop.motions[i].yawRad);
            if (turn.inlierRatio < settings_.minInlierRatio) continue;
            turn.motion.yawRad =
                loop.motions[i].yawRad + wrapAngle(turn.motion.yawRad - loop.motions[i].yawRad);
            loop.motions[i] = turn.motion;
        }
        const auto centre = turnCentre(loop.motions);
        if (!centre) continue;
        loop.centre += *centre;
        moveOntoCentre(loop.motions, *centre);
        for (CloudXYZRGB& view : points) {
            for (auto& p : view) {
                p.x -= float(centre->x());
                p.y -= float(centre->y());
            }
        }
    }
    return loop;
}

TemplateLibrary GuidedCapture::library(const std::string& sourceName) const {
    if (!state_.done) throw std::logic_error("the guided capture has not taken all its views");
    std::vector<TemplateView> views = views_;
    const ClosedLoop loop = closedLoopMotions();
    const std::vector<TableMotion>& motions = loop.motions;
    for (std::size_t i = 0; i < views.size(); ++i) views[i].yawRad = motions[i].yawRad;
    for (TemplateView& view : views) {
        view.yawRad = std::fmod(view.yawRad, 2.0 * M_PI);
        if (view.yawRad < 0.0) view.yawRad += 2.0 * M_PI;
    }
    std::sort(views.begin() + 1, views.end(),
              [](const auto& a, const auto& b) { return a.yawRad < b.yawRad; });
    for (std::size_t i = 0; i < views.size(); ++i) views[i].index = int(i);
    // The library keeps turns about one axis only: the centre the re-measured motions turned
    // about, so that the slides it cannot keep are the least.
    const Eigen::Isometry3d cameraFromTurntable =
        *cameraFromTurntable_ * Eigen::Translation3d(loop.centre.x(), loop.centre.y(), 0.0);
    return assembleLibrary(name_, kind_, sourceName, cameraFromTurntable, std::move(views),
                           params_);
}

}  // namespace lasergrasp::core
