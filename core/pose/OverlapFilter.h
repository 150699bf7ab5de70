#pragma once

#include <memory>

#include "cloud/CloudTypes.h"
#include "params/ParameterTable.h"

namespace lasergrasp::core {

// The overlap filter of the paper's precise match (section 3.4, Eqs. 3-6):
//   X_c = f S_xy(X),  N_c = f S_xy(N),  lambda = 1 - 2/k,  1/3 <= f <= eta = lambda.
// Interpretation implemented here: S_xy(C) is the axis-aligned box of cloud C's extent in the
// camera x-y plane (x right, y down; depth is ignored); f S_xy(C) is that box scaled by f about
// its centre; the filter keeps the points of C inside it. A template X and the target N differ by
// at most one template step (2*pi/k) of turn about the vertical axis, so the surface both see is
// the central part of each view: the fringe of one view is out of sight in the other, and
// keypoints there have no counterpart. The admissible f from k is [1/3, 1 - 2/k]: the upper bound
// shrinks the box more the coarser the library, the lower bound keeps enough surface to register.
// For k <= 3 the range is empty (1 - 2/k < 1/3): too few templates for the filter.

/// Tunables of the overlap filter (pose.overlap.* in the parameter table).
struct OverlapSettings {
    double fraction{};  ///< f; clamped into overlapRange(k) by clampOverlapFraction

    /// Reads pose.overlap.* from a parameter set.
    static OverlapSettings fromParameters(const ParameterSet& params);
};

/// The admissible scale factors f of the overlap filter for a library of k views.
struct OverlapRange {
    double min = 1.0 / 3.0;  ///< 1/3
    double max = 0.0;        ///< eta = lambda = 1 - 2/k
    bool valid = false;      ///< min <= max, i.e. k > 3
};

/// [1/3, 1 - 2/k]; valid = false for k <= 3, where no f is admissible.
OverlapRange overlapRange(int k);

/// f clamped into overlapRange(k); for an invalid range (k <= 3) or a non-finite f, 1 (the filter
/// keeps every point: with too few templates there is no overlap bound to apply).
double clampOverlapFraction(double f, int k);

/// The finite points of `cloud` inside f S_xy(cloud): the x-y bounding box of its finite points
/// scaled by f about its centre (bounds included). f is clamped to [0, 1]; f = 1 keeps every
/// finite point, a non-finite f keeps none. An empty or all-NaN cloud gives an empty cloud.
/// Never throws.
std::shared_ptr<CloudXYZRGB> overlapFilter(const CloudXYZRGB& cloud, double f);

}  // namespace lasergrasp::core
