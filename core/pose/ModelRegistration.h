#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "cloud/CloudTypes.h"
#include "pose/Registration.h"

namespace lasergrasp::core {

/// A model cloud with normals (the fused multi-view model of a template library) prepared once
/// for many point-to-plane ICP refinements of observed clouds onto it.
///
/// Point-to-plane, not point-to-point: against a model merged from several views, each sampled
/// on its own pixel grid, the nearest-point distance is bumpy at the sampling scale, and
/// point-to-point ICP stops in those bumps up to a degree from the best pose. The distance to
/// the tangent plane is smooth. With settings.icpPlanar the motion is a turn about z and a shift
/// in x and y (clouds in the table frame), point-to-point along the directions the planes do not
/// hold; with settings.icpTiltOnly a tilt and a height change; otherwise it is free (6-DoF).
class ModelTarget {
public:
    /// Normals from the neighbours within `normalRadiusM`.
    ModelTarget(const CloudXYZRGB& model, double normalRadiusM);

    /// ICP of `observed` (finite points, downsampled to settings.voxelLeafM) onto the model from
    /// `initial`, the rejection distance halving from icpStartDistanceM to icpMaxDistanceM;
    /// fitness as registerClouds measures it. Never throws: too few points or a PCL failure
    /// give converged = false and a status.
    RegistrationResult refine(const CloudXYZRGB& observed, const Eigen::Matrix4f& initial,
                              const RegistrationSettings& settings) const;

    /// The fitness of `observed` (downsampled to settings.voxelLeafM) placed on the model by
    /// `transform`, as refine() measures it, without moving it. converged = false and a status
    /// when too few points are left.
    RegistrationResult fitness(const CloudXYZRGB& observed, const Eigen::Matrix4f& transform,
                               const RegistrationSettings& settings) const;

    /// Points of the model.
    int size() const;

    /// For each placement of the model in `cameraFromModel`: of the model points that a camera
    /// at the origin would see (the nearest along their ray, rays `raySpacingRad` apart), the
    /// share that no point of `observed` (camera frame) lies within `explainM` of. A pose putting
    /// a cup's handle in view where the camera saw none is wrong. 1 where the model shows
    /// nothing or nothing was observed.
    std::vector<double> unexplainedShares(const std::vector<Eigen::Matrix4f>& cameraFromModel,
                                          const CloudXYZRGB& observed, double raySpacingRad,
                                          double explainM) const;

private:
    /// refine() with `move`, fitness() without.
    RegistrationResult placed(const CloudXYZRGB& observed, const Eigen::Matrix4f& initial,
                              const RegistrationSettings& settings, bool move) const;

    struct Prepared;  // PCL types stay out of this header
    std::shared_ptr<const Prepared> prepared_;
};

}  // namespace lasergrasp::core
