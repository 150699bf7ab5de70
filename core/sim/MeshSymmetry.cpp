#include "sim/MeshSymmetry.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace lasergrasp::core {

namespace {

/// About two samples per square millimetre, capped: enough for a 2 mm tolerance on the kitchen
/// objects of the simulation. Sampled by hand because PCL's mesh sampler is a tool, not library.
pcl::PointCloud<pcl::PointXYZ>::Ptr sampleSurface(const Mesh& mesh, std::mt19937& rng) {
    std::vector<double> cumulative;
    double total = 0.0;
    for (const auto& t : mesh.triangles) {
        const Eigen::Vector3f a = mesh.vertices[std::size_t(t[0])];
        const Eigen::Vector3f b = mesh.vertices[std::size_t(t[1])];
        const Eigen::Vector3f c = mesh.vertices[std::size_t(t[2])];
        total += 0.5 * double((b - a).cross(c - a).norm());
        cumulative.push_back(total);
    }
    auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    if (total <= 0.0) return cloud;
    const int samples = int(std::clamp(total * 2e6, 2000.0, 80000.0));
    std::uniform_real_distribution<double> pick(0.0, total);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (int i = 0; i < samples; ++i) {
        const auto it = std::lower_bound(cumulative.begin(), cumulative.end(), pick(rng));
        const auto& t = mesh.triangles[std::size_t(it - cumulative.begin())];
        float u = unit(rng), v = unit(rng);
        if (u + v > 1.0f) u = 1.0f - u, v = 1.0f - v;
        const Eigen::Vector3f p =
            mesh.vertices[std::size_t(t[0])] +
            u * (mesh.vertices[std::size_t(t[1])] - mesh.vertices[std::size_t(t[0])]) +
            v * (mesh.vertices[std::size_t(t[2])] - mesh.vertices[std::size_t(t[0])]);
        cloud->push_back({p.x(), p.y(), p.z()});
    }
    return cloud;
}

/// Turns (deg) a body of revolution must survive: irregular, so that no n-fold symmetry passes.
constexpr double kRevolutionTestDeg[] = {23.0, 90.0, 137.0, 211.0};
constexpr int kMaxTurnOrder = 6;

}  // namespace

std::string MeshSymmetry::name() const {
    if (sphereCentre) return "sphere";
    if (turnsAboutZ == 0) return "revolution";
    if (turnsAboutZ == 1) return "none";
    if (turnsAboutZ == 2) return "half turn";
    return "1/" + std::to_string(turnsAboutZ) + " turn";
}

MeshSymmetry meshSymmetry(const Mesh& mesh, double toleranceM) {
    MeshSymmetry symmetry;
    std::mt19937 rng(7);
    const auto surface = sampleSurface(mesh, rng);
    if (surface->empty()) return symmetry;
    pcl::KdTreeFLANN<pcl::PointXYZ> tree;
    tree.setInputCloud(surface);
    std::vector<int> index(1);
    std::vector<float> sqDist(1);
    const float limit = float(toleranceM * toleranceM);
    const auto keeps = [&](const Eigen::Affine3f& motion) {
        return std::all_of(surface->begin(), surface->end(), [&](const pcl::PointXYZ& p) {
            const Eigen::Vector3f q = motion * p.getVector3fMap();
            tree.nearestKSearch(pcl::PointXYZ(q.x(), q.y(), q.z()), 1, index, sqDist);
            return sqDist[0] <= limit;
        });
    };
    const auto turn = [](double deg, const Eigen::Vector3f& axis) {
        return Eigen::Affine3f(Eigen::AngleAxisf(float(deg * M_PI / 180.0), axis));
    };
    const Eigen::Vector3f z = Eigen::Vector3f::UnitZ();
    const bool revolution =
        std::all_of(std::begin(kRevolutionTestDeg), std::end(kRevolutionTestDeg),
                    [&](double deg) { return keeps(turn(deg, z)); });
    if (revolution) {
        symmetry.turnsAboutZ = 0;
        // A body of revolution that also turns onto itself by a quarter turn about a horizontal
        // axis through its centre is a sphere (an orange flattened by 3 mm is not).
        Eigen::Vector3f centre = Eigen::Vector3f::Zero();
        for (const auto& p : surface->points) centre += p.getVector3fMap();
        centre /= float(surface->size());
        const Eigen::Affine3f aboutX = Eigen::Translation3f(centre) *
                                       turn(90.0, Eigen::Vector3f::UnitX()) *
                                       Eigen::Translation3f(-centre);
        if (keeps(aboutX)) symmetry.sphereCentre = centre.cast<double>();
        return symmetry;
    }
    for (int n = kMaxTurnOrder; n >= 2; --n) {
        if (keeps(turn(360.0 / n, z))) {
            symmetry.turnsAboutZ = n;
            break;
        }
    }
    return symmetry;
}

}  // namespace lasergrasp::core
