#include "pose/OverlapFilter.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace lasergrasp::core {

OverlapSettings OverlapSettings::fromParameters(const ParameterSet& p) {
    OverlapSettings s;
    s.fraction = p.get(param::pose_overlap_fraction);
    return s;
}

OverlapRange overlapRange(int k) {
    OverlapRange r;
    r.max = k > 0 ? 1.0 - 2.0 / k : 0.0;
    r.valid = k > 3;  // k = 3 leaves the single value 1/3: no range, reported as none
    return r;
}

double clampOverlapFraction(double f, int k) {
    const OverlapRange r = overlapRange(k);
    if (!r.valid || !std::isfinite(f)) return 1.0;
    return std::clamp(f, r.min, r.max);
}

std::shared_ptr<CloudXYZRGB> overlapFilter(const CloudXYZRGB& cloud, double f) {
    auto out = std::make_shared<CloudXYZRGB>();
    if (std::isnan(f)) return out;
    f = std::clamp(f, 0.0, 1.0);
    const auto finite = [](const pcl::PointXYZRGB& p) {
        return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    };
    float lo[2] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max()};
    float hi[2] = {std::numeric_limits<float>::lowest(), std::numeric_limits<float>::lowest()};
    for (const auto& p : cloud.points) {
        if (!finite(p)) continue;
        lo[0] = std::min(lo[0], p.x);
        hi[0] = std::max(hi[0], p.x);
        lo[1] = std::min(lo[1], p.y);
        hi[1] = std::max(hi[1], p.y);
    }
    if (lo[0] > hi[0]) return out;  // no finite point
    double min[2], max[2];
    for (int a = 0; a < 2; ++a) {
        const double centre = 0.5 * (double(lo[a]) + double(hi[a]));
        const double half = 0.5 * f * (double(hi[a]) - double(lo[a]));
        min[a] = centre - half;
        max[a] = centre + half;
    }
    for (const auto& p : cloud.points) {
        if (finite(p) && p.x >= min[0] && p.x <= max[0] && p.y >= min[1] && p.y <= max[1]) {
            out->push_back(p);
        }
    }
    out->is_dense = true;
    return out;
}

}  // namespace lasergrasp::core
