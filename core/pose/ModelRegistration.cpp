// GCC 12 warns (-Warray-bounds, a false positive) inside Eigen's SSE code that PCL's ICP
// instantiates; see Registration.cpp. Likewise -Wuse-after-free inside Eigen's squaredNorm() of
// a product temporary (Eigen code that PCL instantiates), issued after inlining.
#pragma GCC diagnostic ignored "-Warray-bounds"
#pragma GCC diagnostic ignored "-Wuse-after-free"

#include "pose/ModelRegistration.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <optional>
#include <unordered_map>

#include <pcl/common/io.h>
#include <pcl/common/transforms.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/transformation_estimation_point_to_plane_lls.h>
#include <Eigen/Eigenvalues>
#include <flann/flann.hpp>

#include "pose/CloudPreparation.h"

namespace lasergrasp::core {

namespace {

using PointN = pcl::PointXYZRGBNormal;

constexpr double kStepM = 1e-5;
constexpr double kStepRad = 0.01 * M_PI / 180.0;
using CloudN = pcl::PointCloud<PointN>;

CloudN::Ptr withNormals(const CloudXYZRGB::Ptr& cloud, double normalRadiusM) {
    auto out = std::make_shared<CloudN>();
    if (cloud->empty()) return out;
    pcl::concatenateFields(*cloud, *estimateNormals(cloud, normalRadiusM), *out);
    // Points whose neighbourhood gave no normal cannot take part in point-to-plane ICP.
    CloudN::Ptr finite = std::make_shared<CloudN>();
    for (const auto& p : out->points) {
        if (std::isfinite(p.normal_x) && std::isfinite(p.normal_y) && std::isfinite(p.normal_z))
            finite->push_back(p);
    }
    return finite;
}

/// Point-to-plane estimation of a constrained motion, moving only along the directions the data
/// hold: each step solves the linearized least squares (small turns about the source's centroid,
/// scaled by the points' RMS radius so that the unknowns are all lengths) in the eigenbasis of
/// its normal matrix, and the eigen-directions whose eigenvalue per correspondence is under
/// `minEigenvalue` are degenerate (degeneracy-aware, after Zhang, Kaess and Singh, ICRA 2016).
/// Two motions:
/// - Tilt: a turn about the horizontal axes and a shift along z (table frame). A free 6-DoF ICP
///   of a cup slides it 4-5 cm down its own axis: the wall is a cylinder, which holds nothing
///   along its axis, and once the few rim points fall beyond the rejection distance they cost
///   nothing either. Degenerate directions stay as they were.
/// - Planar: a turn about z and a shift along the table. A fork or a spoon lying flat shows its
///   face, whose normals all point up: the distances to those planes hold nothing along the
///   table, and the fit slid a fork 5-13 mm along its length. Degenerate directions take the
///   point-to-point solution of the points beyond the model's outline instead: those whose
///   nearest model point lies further than `outlineM` along the surface. Inside the outline the
///   nearest point is a neighbour on the model's sampling grid, and point-to-point ICP sticks
///   to that grid well short of the truth.
/// Written by hand because PCL's point-to-plane estimations solve the whole system of their
/// motion; the linearization is theirs.
class ConstrainedPointToPlane : public pcl::registration::TransformationEstimation<PointN, PointN> {
public:
    /// The unknowns: turns about x, y, z (times the radius), then shifts along x, y, z.
    using Vector6 = Eigen::Matrix<double, 6, 1>;

    ConstrainedPointToPlane(bool planar, double minEigenvalue, double outlineM)
        : dofs_(planar ? std::array<int, 3>{2, 3, 4} : std::array<int, 3>{0, 1, 5}),
          pointToPointWhereDegenerate_(planar),
          minEigenvalue_(minEigenvalue),
          outlineM_(outlineM) {}

    void estimateRigidTransformation(const CloudN& source, const CloudN& target,
                                     Matrix4& transform) const override {
        pcl::Correspondences c;
        for (std::size_t i = 0; i < source.size(); ++i) c.emplace_back(int(i), int(i), 0.0f);
        estimateRigidTransformation(source, target, c, transform);
    }

    void estimateRigidTransformation(const CloudN& source, const pcl::Indices& sourceIndices,
                                     const CloudN& target, Matrix4& transform) const override {
        pcl::Correspondences c;
        for (std::size_t i = 0; i < sourceIndices.size(); ++i)
            c.emplace_back(sourceIndices[i], int(i), 0.0f);
        estimateRigidTransformation(source, target, c, transform);
    }

    void estimateRigidTransformation(const CloudN& source, const pcl::Indices& sourceIndices,
                                     const CloudN& target, const pcl::Indices& targetIndices,
                                     Matrix4& transform) const override {
        pcl::Correspondences c;
        for (std::size_t i = 0; i < sourceIndices.size(); ++i)
            c.emplace_back(sourceIndices[i], targetIndices[i], 0.0f);
        estimateRigidTransformation(source, target, c, transform);
    }

    void estimateRigidTransformation(const CloudN& source, const CloudN& target,
                                     const pcl::Correspondences& correspondences,
                                     Matrix4& transform) const override {
        transform.setIdentity();
        if (correspondences.size() < 3) return;
        const auto point = [&](const pcl::Correspondence& c) {
            return source[std::size_t(c.index_query)].getVector3fMap().cast<double>();
        };
        Eigen::Vector3d centre = Eigen::Vector3d::Zero();
        for (const auto& c : correspondences) centre += point(c);
        centre /= double(correspondences.size());
        double radius = 0.0;
        for (const auto& c : correspondences) radius += (point(c) - centre).squaredNorm();
        radius = std::max(std::sqrt(radius / double(correspondences.size())), 1e-3);
        // p' = p + w x (p - c) + t: a residual along direction u has the row ((p - c) x u, u).
        NormalEquations plane, pointToPoint;
        for (const auto& c : correspondences) {
            const Eigen::Vector3d p = point(c);
            const auto& match = target[std::size_t(c.index_match)];
            const Eigen::Vector3d q = match.getVector3fMap().cast<double>();
            const Eigen::Vector3d n = match.getNormalVector3fMap().cast<double>();
            plane.add(row(p - centre, n, radius), n.dot(q - p));
            if (!pointToPointWhereDegenerate_ || ((q - p) - n * n.dot(q - p)).norm() < outlineM_)
                continue;
            for (int k = 0; k < 3; ++k)
                pointToPoint.add(row(p - centre, Eigen::Vector3d::Unit(k), radius), (q - p)(k));
        }
        const Eigen::Vector3d x = solve(plane, pointToPoint, double(correspondences.size()));
        Vector6 motion = Vector6::Zero();
        for (std::size_t i = 0; i < dofs_.size(); ++i) motion(dofs_[i]) = x(Eigen::Index(i));
        const Eigen::Vector3d w = motion.head<3>() / radius;
        const Eigen::Matrix3d r = w.norm() > 0.0
                                      ? Eigen::AngleAxisd(w.norm(), w.normalized()).matrix()
                                      : Eigen::Matrix3d::Identity();
        Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
        m.block<3, 3>(0, 0) = r;
        m.block<3, 1>(0, 3) = centre + motion.tail<3>() - r * centre;
        transform = m.cast<float>();
    }

private:
    /// Keeps a solve finite where no row was added (no point lies beyond the outline).
    static constexpr double kRidge = 1e-9;

    /// The least-squares normal equations A^T A x = A^T b over the three chosen unknowns.
    struct NormalEquations {
        void add(const Eigen::Vector3d& row, double b) {
            ata += row * row.transpose();
            atb += row * b;
        }
        /// The solution, finite (no motion) where no row was added.
        Eigen::Vector3d ridgeSolution() const {
            return (ata + kRidge * Eigen::Matrix3d::Identity()).ldlt().solve(atb);
        }
        Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
        Eigen::Vector3d atb = Eigen::Vector3d::Zero();
    };

    /// The row of a residual along `u` at `arm` from the centre, over the chosen unknowns.
    Eigen::Vector3d row(const Eigen::Vector3d& arm, const Eigen::Vector3d& u, double radius) const {
        Vector6 full;
        full << arm.cross(u) / radius, u;
        return {full(dofs_[0]), full(dofs_[1]), full(dofs_[2])};
    }

    /// The point-to-plane solution along the directions it holds; along the others the
    /// point-to-point one (planar, solved only when some direction is degenerate) or none (tilt).
    Eigen::Vector3d solve(const NormalEquations& plane, const NormalEquations& pointToPoint,
                          double count) const {
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(plane.ata);
        std::optional<Eigen::Vector3d> fallback;
        Eigen::Vector3d x = Eigen::Vector3d::Zero();
        for (int i = 0; i < 3; ++i) {
            const double lambda = eigen.eigenvalues()(i);
            const Eigen::Vector3d v = eigen.eigenvectors().col(i);
            if (lambda >= minEigenvalue_ * count && lambda > 0.0) {
                x += v * (v.dot(plane.atb) / lambda);
            } else if (pointToPointWhereDegenerate_) {
                if (!fallback) fallback = pointToPoint.ridgeSolution();
                x += v * v.dot(*fallback);
            }
        }
        return x;
    }

    std::array<int, 3> dofs_;
    bool pointToPointWhereDegenerate_;
    double minEigenvalue_;  ///< per correspondence, in the unit-normal scale (0..1)
    double outlineM_;
};

/// Point-to-plane estimation: for the planar motion and for a tilt alone,
/// ConstrainedPointToPlane; for the free motion, PCL's linear least squares one (small-angle
/// linearization, a 6x6 solve per iteration).
pcl::registration::TransformationEstimation<PointN, PointN>::Ptr pointToPlaneEstimation(
    const RegistrationSettings& settings) {
    if (settings.icpTiltOnly || settings.icpPlanar)
        return std::make_shared<ConstrainedPointToPlane>(
            settings.icpPlanar, settings.icpMinEigenvalue, settings.icpOutlineM);
    return std::make_shared<
        pcl::registration::TransformationEstimationPointToPlaneLLS<PointN, PointN>>();
}

/// The nearest model point of every source point, found in one batched FLANN query per ICP
/// iteration. PCL's CorrespondenceEstimation asks its k-d tree point by point, and FLANN opens
/// an OpenMP region for every query: on this machine's virtualised CPUs that costs a system
/// call each, two thirds of an ICP's time. Written by hand because PCL has no batched
/// correspondence estimation; the search itself is FLANN's.
class BatchedCorrespondences : public pcl::registration::CorrespondenceEstimation<PointN, PointN> {
public:
    BatchedCorrespondences(CloudN::ConstPtr model,
                           std::shared_ptr<const flann::Index<flann::L2_Simple<float>>> index)
        : model_(std::move(model)), index_(std::move(index)) {
        corr_name_ = "BatchedCorrespondences";
        setInputTarget(model_);
    }

    void determineCorrespondences(pcl::Correspondences& correspondences,
                                  double maxDistance) override {
        correspondences.clear();
        if (!input_ || input_->empty()) return;
        std::vector<float> queries;
        queries.reserve(3 * input_->size());
        for (const auto& p : input_->points) queries.insert(queries.end(), {p.x, p.y, p.z});
        const std::size_t n = input_->size();
        const flann::Matrix<float> query(queries.data(), n, 3);
        // Flat result matrices: FLANN's vector-of-vectors form allocates twice per query.
        nearest_.assign(n, 0);
        sqDistances_.assign(n, std::numeric_limits<float>::infinity());
        flann::Matrix<std::size_t> nearest(nearest_.data(), n, 1);
        flann::Matrix<float> sqDistances(sqDistances_.data(), n, 1);
        flann::SearchParams params(-1);
        // One thread: the estimator runs its independent ICPs on the pose threads instead, and
        // FLANN's own threads over one batch of a few thousand queries gained nothing.
        params.cores = 1;
        index_->knnSearch(query, nearest, sqDistances, 1, params);
        const auto limit = float(maxDistance * maxDistance);
        for (std::size_t i = 0; i < n; ++i) {
            if (sqDistances_[i] <= limit)
                correspondences.emplace_back(int(i), int(nearest_[i]), sqDistances_[i]);
        }
    }

    void determineReciprocalCorrespondences(pcl::Correspondences& correspondences,
                                            double maxDistance) override {
        determineCorrespondences(correspondences, maxDistance);  // not used by this ICP
    }

    pcl::registration::CorrespondenceEstimationBase<PointN, PointN>::Ptr clone() const override {
        return std::make_shared<BatchedCorrespondences>(model_, index_);
    }

private:
    CloudN::ConstPtr model_;
    std::shared_ptr<const flann::Index<flann::L2_Simple<float>>> index_;
    std::vector<std::size_t> nearest_;  ///< per query, kept between iterations
    std::vector<float> sqDistances_;
};

/// ModelTarget::unexplainedShares for one placement of `model`, the observed points in a tree.
double unexplainedShare(const CloudN& model, const Eigen::Matrix4f& cameraFromModel,
                        const pcl::search::KdTree<pcl::PointXYZRGB>& observed, double raySpacingRad,
                        double explainM) {
    // A z-buffer over ray directions (x/z, y/z) of the model's points, by hand: PCL has no
    // point visibility test for a given pose. A point within kOcclusionM of the nearest on its
    // ray counts as seen (the model's points scatter by a millimetre or two). The model's
    // normals are not used: they face the turntable's origin, not out of the object.
    constexpr float kOcclusionM = 0.004f;
    CloudN placed;  // its normals stay as they were: not used
    pcl::transformPointCloud(model, placed, cameraFromModel);
    const auto cell = [&](const PointN& p) {
        const auto u = std::int64_t(std::floor(p.x / p.z / raySpacingRad));
        const auto v = std::int64_t(std::floor(p.y / p.z / raySpacingRad));
        // Packed unsigned: shifting a negative value left is undefined before C++20.
        return (std::uint64_t(u) << 32) ^ (std::uint64_t(v) & 0xffffffffu);
    };
    std::unordered_map<std::uint64_t, float> nearest;
    for (const auto& p : placed.points) {
        if (p.z <= 0.0f) continue;
        auto [it, inserted] = nearest.emplace(cell(p), p.z);
        if (!inserted) it->second = std::min(it->second, p.z);
    }
    pcl::Indices index(1);
    std::vector<float> sqDistance(1);
    int seen = 0, unexplained = 0;
    for (const auto& p : placed.points) {
        if (p.z <= 0.0f || p.z > nearest[cell(p)] + kOcclusionM) continue;
        ++seen;
        pcl::PointXYZRGB q;
        q.getVector3fMap() = p.getVector3fMap();
        if (observed.nearestKSearch(q, 1, index, sqDistance) < 1 ||
            sqDistance[0] > float(explainM * explainM))
            ++unexplained;
    }
    return seen ? double(unexplained) / seen : 1.0;
}

/// ICP of `source` onto `model` (FLANN `index` over its points) from `transform`, the rejection
/// distance halving from icpStartDistanceM to icpMaxDistanceM; `transform` becomes the result.
/// False when an ICP round does not converge (`transform` stays at the last converged round).
/// `tree`, the model's own k-d tree, is handed to PCL's ICP so that it does not build one over
/// the model at every call (it searches nothing with it: the correspondences are batched).
bool alignOntoModel(const CloudN::ConstPtr& source, const CloudN::ConstPtr& model,
                    const pcl::search::KdTree<PointN>::Ptr& tree,
                    const std::shared_ptr<const flann::Index<flann::L2_Simple<float>>>& index,
                    const RegistrationSettings& s, Eigen::Matrix4f& transform) {
    const auto estimation = pointToPlaneEstimation(s);
    for (double d = std::max(s.icpStartDistanceM, s.icpMaxDistanceM);; d /= 2.0) {
        const double distance = std::max(d, s.icpMaxDistanceM);
        pcl::IterativeClosestPoint<PointN, PointN> icp;
        icp.setInputSource(source);
        icp.setInputTarget(model);
        icp.setSearchMethodTarget(tree, true);
        icp.setCorrespondenceEstimation(std::make_shared<BatchedCorrespondences>(model, index));
        icp.setTransformationEstimation(estimation);
        icp.setMaxCorrespondenceDistance(distance);
        icp.setMaximumIterations(s.icpIterations);
        // Converged when a step moves the points by less than 10 um and turns them by less
        // than 0.01 deg: far below the sensor noise.
        icp.setTransformationEpsilon(kStepM * kStepM);
        icp.setTransformationRotationEpsilon(std::cos(kStepRad));
        CloudN aligned;
        icp.align(aligned, transform);
        if (!icp.hasConverged()) return false;
        transform = icp.getFinalTransformation();
        if (distance <= s.icpMaxDistanceM) return true;
    }
}

}  // namespace

struct ModelTarget::Prepared {
    CloudN::Ptr model;
    pcl::search::KdTree<PointN>::Ptr tree;  ///< for the fitness
    std::vector<float> xyz;                 ///< the model's points for FLANN, x y z each
    std::shared_ptr<const flann::Index<flann::L2_Simple<float>>> index;  ///< over `xyz`
};

ModelTarget::ModelTarget(const CloudXYZRGB& model, double normalRadiusM) {
    auto prepared = std::make_shared<Prepared>();
    prepared->model = withNormals(finitePoints(model), normalRadiusM);
    prepared->tree = std::make_shared<pcl::search::KdTree<PointN>>();
    if (!prepared->model->empty()) {
        prepared->tree->setInputCloud(prepared->model);
        for (const auto& p : prepared->model->points)
            prepared->xyz.insert(prepared->xyz.end(), {p.x, p.y, p.z});
        auto index = std::make_shared<flann::Index<flann::L2_Simple<float>>>(
            flann::Matrix<float>(prepared->xyz.data(), prepared->model->size(), 3),
            flann::KDTreeSingleIndexParams(15));
        index->buildIndex();
        prepared->index = index;
    }
    prepared_ = prepared;
}

int ModelTarget::size() const {
    return int(prepared_->model->size());
}

std::vector<double> ModelTarget::unexplainedShares(
    const std::vector<Eigen::Matrix4f>& cameraFromModel, const CloudXYZRGB& observed,
    double raySpacingRad, double explainM) const {
    const auto observedPoints = finitePoints(observed);
    if (observedPoints->empty()) return std::vector<double>(cameraFromModel.size(), 1.0);
    pcl::search::KdTree<pcl::PointXYZRGB> tree;
    tree.setInputCloud(observedPoints);
    return inParallel(cameraFromModel.size(), [&](std::size_t i) {
        return unexplainedShare(*prepared_->model, cameraFromModel[i], tree, raySpacingRad,
                                explainM);
    });
}

RegistrationResult ModelTarget::refine(const CloudXYZRGB& observed, const Eigen::Matrix4f& initial,
                                       const RegistrationSettings& s) const {
    return placed(observed, initial, s, true);
}

RegistrationResult ModelTarget::fitness(const CloudXYZRGB& observed,
                                        const Eigen::Matrix4f& transform,
                                        const RegistrationSettings& s) const {
    return placed(observed, transform, s, false);
}

RegistrationResult ModelTarget::placed(const CloudXYZRGB& observed, const Eigen::Matrix4f& initial,
                                       const RegistrationSettings& s, bool move) const {
    RegistrationResult r;
    r.transform = r.coarseTransform = initial;
    try {
        CloudN::Ptr src = std::make_shared<CloudN>();
        pcl::copyPointCloud(*voxelDownsample(finitePoints(observed), s.voxelLeafM), *src);
        r.sourcePoints = int(src->size());
        r.targetPoints = size();
        if (r.sourcePoints < s.minPoints || r.targetPoints < s.minPoints) {
            r.status = "model ICP: " + std::to_string(r.sourcePoints) + " observed and " +
                       std::to_string(r.targetPoints) + " model points, need at least " +
                       std::to_string(s.minPoints) + " of each";
            return r;
        }
        bool converged = true;
        if (move) {
            timeStage(r.timings, "icp", [&] {
                converged = alignOntoModel(src, prepared_->model, prepared_->tree, prepared_->index,
                                           s, r.transform);
            });
        }
        CloudN moved;
        pcl::transformPointCloud(*src, moved, r.transform);
        fitnessAgainstTree(moved, *prepared_->tree, s.inlierDistanceM, r);
        r.converged = converged;
        r.status = (converged ? std::string("registered: ") : "model ICP did not converge: ") +
                   fitnessText(r);
    } catch (const std::exception& e) {  // PCL throws on some degenerate inputs; never crash
        r.converged = false;
        r.status = std::string("model ICP failed: ") + e.what();
    }
    return r;
}

}  // namespace lasergrasp::core
