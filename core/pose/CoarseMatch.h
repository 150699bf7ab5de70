#pragma once

#include <string>
#include <vector>

#include "cloud/CloudTypes.h"
#include "params/ParameterTable.h"
#include "pose/TemplateLibrary.h"

namespace lasergrasp::core {

/// Tunables of the VFH descriptor of the coarse match (pose.vfh.* in the parameter table).
struct VfhSettings {
    double voxelLeafM{};     ///< the cloud is downsampled to this leaf first
    double normalRadiusM{};  ///< normal estimation search radius
    int minPoints{};         ///< fewer points after downsampling: no descriptor (all NaN)

    /// Reads pose.vfh.* from a parameter set.
    static VfhSettings fromParameters(const ParameterSet& params);
};

/// Which template a target's VFH is nearest to, how clearly, and why not when it is none.
struct CoarseMatchResult {
    int best = -1;                  ///< index into the templates, -1 when there is no match
    std::vector<double> distances;  ///< chi-square distance to every template (NaN: unusable)
    double bestDistance = 0.0;
    double secondDistance = 0.0;  ///< distance of the runner-up (= bestDistance with one template)
    /// 1 - best / second: 0 when the runner-up is as near as the best (ambiguous), towards 1 when
    /// the best is much nearer. 0 with a single template (nothing to compare against).
    double margin = 0.0;
    std::string status;  ///< "template 2 of 6: chi-square 0.031, margin 0.42", "no templates"
};

/// The Viewpoint Feature Histogram (PCL VFHEstimation) of an object cloud in the camera frame:
/// non-finite points removed, voxel-downsampled, normals oriented towards the camera origin, and
/// the viewpoint at the camera origin, so that the histogram's viewpoint part encodes how the
/// object faces the camera. Returned as PCL computes it (each sub-histogram in percent).
/// A cloud with fewer than settings.minPoints points after downsampling, or invalid settings,
/// give an all-NaN descriptor, which matchVfh reports rather than matches. Never throws.
VfhDescriptor computeVfh(const CloudXYZRGB& cloud, const VfhSettings& settings);

/// The template whose VFH is nearest to the target's (paper section 3.3).
/// Metric: chi-square, sum (a-b)^2 / (a+b), on histograms normalized to unit sum. It is the usual
/// histogram distance (PCL's VFH recognition tutorial uses it): a difference in a bin counts
/// relative to the bin's mass, so the sparse viewpoint bins that tell views of one object apart
/// are not drowned by the large shape bins, as they are under L2. Range 0 (equal) .. 2.
/// An empty template list or a non-finite target gives best = -1 and a status; a non-finite
/// template gets a NaN distance and is never chosen.
CoarseMatchResult matchVfh(const VfhDescriptor& target,
                           const std::vector<VfhDescriptor>& templates);

}  // namespace lasergrasp::core
