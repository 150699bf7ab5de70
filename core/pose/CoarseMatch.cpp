#include "pose/CoarseMatch.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>

#include <pcl/features/vfh.h>
#include <pcl/search/kdtree.h>

#include "pose/CloudPreparation.h"

namespace lasergrasp::core {

namespace {

VfhDescriptor nanDescriptor() {
    VfhDescriptor d;
    d.fill(std::numeric_limits<float>::quiet_NaN());
    return d;
}

VfhDescriptor computeVfhUnchecked(const CloudXYZRGB& cloud, const VfhSettings& s) {
    if (!(s.voxelLeafM > 0.0) || !(s.normalRadiusM > 0.0)) return nanDescriptor();
    const CloudXYZRGB::Ptr points = voxelDownsample(finitePoints(cloud), s.voxelLeafM);
    if (int(points->size()) < std::max(s.minPoints, 3)) return nanDescriptor();
    const auto normals = estimateNormals(points, s.normalRadiusM);

    pcl::VFHEstimation<pcl::PointXYZRGB, pcl::Normal, pcl::VFHSignature308> vfh;
    vfh.setInputCloud(points);
    vfh.setInputNormals(normals);
    vfh.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZRGB>>());
    vfh.setViewPoint(0.0f, 0.0f, 0.0f);
    pcl::PointCloud<pcl::VFHSignature308> out;
    vfh.compute(out);
    if (out.size() != 1) return nanDescriptor();
    VfhDescriptor d;
    std::copy(std::begin(out[0].histogram), std::end(out[0].histogram), d.begin());
    return d;
}

/// `d` scaled to unit sum into `out`; false when it holds a non-finite or negative bin or sums to
/// zero, i.e. when it is not a histogram.
bool normalized(const VfhDescriptor& d, std::array<double, 308>& out) {
    double sum = 0.0;
    for (float v : d) {
        if (!std::isfinite(v) || v < 0.0f) return false;
        sum += v;
    }
    if (!(sum > 0.0)) return false;
    for (std::size_t i = 0; i < d.size(); ++i) out[i] = d[i] / sum;
    return true;
}

double chiSquare(const std::array<double, 308>& a, const std::array<double, 308>& b) {
    double sum = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const double total = a[i] + b[i];
        if (total > 0.0) sum += (a[i] - b[i]) * (a[i] - b[i]) / total;
    }
    return sum;
}

}  // namespace

VfhSettings VfhSettings::fromParameters(const ParameterSet& p) {
    VfhSettings s;
    s.voxelLeafM = p.get(param::pose_vfh_voxel_leaf_m);
    s.normalRadiusM = p.get(param::pose_vfh_normal_radius_m);
    s.minPoints = p.get(param::pose_vfh_min_points);
    return s;
}

VfhDescriptor computeVfh(const CloudXYZRGB& cloud, const VfhSettings& settings) {
    try {
        return computeVfhUnchecked(cloud, settings);
    } catch (const std::exception&) {  // PCL throws on some degenerate inputs; NaN says "none"
        return nanDescriptor();
    }
}

CoarseMatchResult matchVfh(const VfhDescriptor& target,
                           const std::vector<VfhDescriptor>& templates) {
    CoarseMatchResult r;
    if (templates.empty()) {
        r.status = "no templates to match against";
        return r;
    }
    std::array<double, 308> t{};
    if (!normalized(target, t)) {
        r.status = "target VFH is not finite (too few points for a descriptor?)";
        return r;
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    r.distances.assign(templates.size(), nan);
    int second = -1;
    for (std::size_t i = 0; i < templates.size(); ++i) {
        std::array<double, 308> h{};
        if (!normalized(templates[i], h)) continue;
        r.distances[i] = chiSquare(t, h);
        if (r.best < 0 || r.distances[i] < r.distances[r.best]) {
            second = r.best;
            r.best = int(i);
        } else if (second < 0 || r.distances[i] < r.distances[second]) {
            second = int(i);
        }
    }
    if (r.best < 0) {
        r.status = "no template has a finite VFH";
        return r;
    }
    r.bestDistance = r.distances[r.best];
    r.secondDistance = second < 0 ? r.bestDistance : r.distances[second];
    r.margin = r.secondDistance > 0.0 ? 1.0 - r.bestDistance / r.secondDistance : 0.0;
    char text[128];
    std::snprintf(text, sizeof text, "template %d of %zu: chi-square %.4f, margin %.2f", r.best,
                  templates.size(), r.bestDistance, r.margin);
    r.status = text;
    return r;
}

}  // namespace lasergrasp::core
