#include <cmath>
#include <map>
#include <optional>
#include <tuple>

#include <gtest/gtest.h>

#include "sim/ProceduralMeshes.h"
#include "sim/RayTriangle.h"
#include "support/MeshTestFiles.h"

namespace lasergrasp::core {
namespace {

using test::signedVolume;

/// Real-size ranges of an object's bounding box in its own frame (metres).
struct SizeRange {
    Eigen::Vector3f min;
    Eigen::Vector3f max;
};

// Ranges from typical household objects: a tennis ball is 6.5-6.9 cm, an orange 7-8 cm, a
// banana 15-22 cm long and 3-4 cm thick, a mug 7.5-8.5 cm across (plus a 2-4 cm handle) and
// 9-10 cm high, a table fork 17-21 cm by 2-3 cm, a table spoon 15-19 cm with a 3.5-5 cm bowl,
// a mouse 10-12 x 5.5-6.5 x 3-4 cm, a small toy 8-12 cm high.
const std::map<ObjectKind, SizeRange>& sizeRanges() {
    static const std::map<ObjectKind, SizeRange> ranges = {
        {ObjectKind::Ball, {{0.060f, 0.060f, 0.060f}, {0.070f, 0.070f, 0.070f}}},
        {ObjectKind::Orange, {{0.070f, 0.070f, 0.060f}, {0.080f, 0.080f, 0.078f}}},
        {ObjectKind::Banana, {{0.150f, 0.040f, 0.030f}, {0.220f, 0.090f, 0.060f}}},
        {ObjectKind::Cup, {{0.100f, 0.075f, 0.090f}, {0.130f, 0.085f, 0.100f}}},
        {ObjectKind::Fork, {{0.170f, 0.020f, 0.003f}, {0.210f, 0.030f, 0.020f}}},
        {ObjectKind::Spoon, {{0.150f, 0.035f, 0.008f}, {0.190f, 0.050f, 0.020f}}},
        {ObjectKind::Mouse, {{0.100f, 0.055f, 0.030f}, {0.120f, 0.065f, 0.040f}}},
        {ObjectKind::Toy, {{0.030f, 0.030f, 0.080f}, {0.100f, 0.100f, 0.120f}}},
    };
    return ranges;
}

/// Number of directed edges without an opposite partner once vertices at the same position
/// are merged: zero for a closed, consistently oriented surface.
int unmatchedEdges(const Mesh& mesh) {
    std::map<std::tuple<long, long, long>, int> ids;
    std::vector<int> weld(mesh.vertices.size());
    for (size_t i = 0; i < mesh.vertices.size(); ++i) {
        const Eigen::Vector3f v = mesh.vertices[i] * 1e6f;  // micrometre grid
        const auto key =
            std::make_tuple(std::lround(v.x()), std::lround(v.y()), std::lround(v.z()));
        weld[i] = ids.emplace(key, static_cast<int>(ids.size())).first->second;
    }
    std::map<std::pair<int, int>, int> edges;
    for (const auto& t : mesh.triangles) {
        for (int k = 0; k < 3; ++k) ++edges[{weld[t[k]], weld[t[(k + 1) % 3]]}];
    }
    int unmatched = 0;
    for (const auto& [edge, count] : edges) {
        const auto reverse = edges.find({edge.second, edge.first});
        if (count != 1 || reverse == edges.end() || reverse->second != 1) ++unmatched;
    }
    return unmatched;
}

/// Distance along the ray to the first triangle hit, if any.
std::optional<float> firstHit(const Mesh& mesh, const Eigen::Vector3f& origin,
                              const Eigen::Vector3f& dir) {
    std::optional<float> best;
    for (const auto& t : mesh.triangles) {
        const auto hit = intersectRayTrianglePlane(origin, dir, mesh.vertices[t[0]],
                                                   mesh.vertices[t[1]], mesh.vertices[t[2]]);
        if (hit && hit->inside() && hit->t > 0.0f && (!best || hit->t < *best)) best = hit->t;
    }
    return best;
}

class EveryKind : public ::testing::TestWithParam<ObjectKind> {};

TEST_P(EveryKind, HasRealSizeAndRestsOnTheTableAroundTheZAxis) {
    const Mesh mesh = makeObjectMesh(GetParam());
    const SizeRange& range = sizeRanges().at(GetParam());
    const Eigen::Vector3f size = mesh.maxCorner() - mesh.minCorner();
    for (int axis = 0; axis < 3; ++axis) {
        EXPECT_GE(size[axis], range.min[axis]) << "axis " << axis;
        EXPECT_LE(size[axis], range.max[axis]) << "axis " << axis;
    }
    EXPECT_NEAR(mesh.minCorner().z(), 0.0f, 1e-6f);
    const Eigen::Vector3f centre = (mesh.minCorner() + mesh.maxCorner()) / 2.0f;
    EXPECT_NEAR(centre.y(), 0.0f, 1e-5f);
    // The cup's axis is the z axis and its handle sticks out along +x.
    if (GetParam() != ObjectKind::Cup) {
        EXPECT_NEAR(centre.x(), 0.0f, 1e-5f);
    }
}

TEST_P(EveryKind, IsSmallAndNonDegenerate) {
    const Mesh mesh = makeObjectMesh(GetParam());
    EXPECT_GE(mesh.triangles.size(), 300u);
    EXPECT_LE(mesh.triangles.size(), 5000u);
    ASSERT_EQ(mesh.normals.size(), mesh.vertices.size());
    for (const auto& t : mesh.triangles) {
        for (int k = 0; k < 3; ++k) {
            ASSERT_GE(t[k], 0);
            ASSERT_LT(t[k], static_cast<int>(mesh.vertices.size()));
        }
        const float area = 0.5f * (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                                      .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]])
                                      .norm();
        EXPECT_GT(area, 1e-10f) << "triangle " << t.transpose();
    }
    for (size_t i = 0; i < mesh.vertices.size(); ++i) {
        ASSERT_TRUE(mesh.vertices[i].allFinite());
        EXPECT_NEAR(mesh.normals[i].norm(), 1.0f, 1e-4f);
    }
}

TEST_P(EveryKind, IsClosedAndFacesOutward) {
    const Mesh mesh = makeObjectMesh(GetParam());
    EXPECT_EQ(unmatchedEdges(mesh), 0);
    EXPECT_GT(signedVolume(mesh), 0.0);
    // Vertex normals agree with the winding of the faces around them.
    int agreeing = 0;
    for (const auto& t : mesh.triangles) {
        const Eigen::Vector3f face = (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                                         .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
        const Eigen::Vector3f smooth = mesh.normals[t[0]] + mesh.normals[t[1]] + mesh.normals[t[2]];
        if (face.dot(smooth) > 0.0f) ++agreeing;
    }
    EXPECT_GE(agreeing, static_cast<int>(0.98 * static_cast<double>(mesh.triangles.size())));
}

TEST_P(EveryKind, HasAPlausibleMaterial) {
    const Material m = defaultMaterial(GetParam());
    EXPECT_TRUE((m.albedoRgb.array() >= 0.0f).all() && (m.albedoRgb.array() <= 1.0f).all());
    EXPECT_GE(m.glossiness, 0.0f);
    EXPECT_LE(m.glossiness, 1.0f);
    EXPECT_GT(m.shininess, 1.0f);
}

INSTANTIATE_TEST_SUITE_P(ProceduralMeshes, EveryKind, ::testing::ValuesIn(kAllObjectKinds),
                         [](const auto& test) { return kindName(test.param); });

TEST(ProceduralMeshes, BallVolumeMatchesItsSphere) {
    const double r = (makeObjectMesh(ObjectKind::Ball).maxCorner().z()) / 2.0;
    const double sphere = 4.0 / 3.0 * M_PI * r * r * r;
    EXPECT_NEAR(signedVolume(makeObjectMesh(ObjectKind::Ball)), sphere, 0.03 * sphere);
}

TEST(ProceduralMeshes, CupIsOpenAtTheTopAndHollow) {
    const Mesh cup = makeObjectMesh(ObjectKind::Cup);
    const float height = cup.maxCorner().z();
    for (const float r : {0.0f, 0.02f}) {
        const auto hit = firstHit(cup, {r, 0.0f, height + 0.1f}, -Eigen::Vector3f::UnitZ());
        ASSERT_TRUE(hit.has_value()) << "r = " << r;
        const float z = height + 0.1f - *hit;
        EXPECT_GT(z, 0.003f) << "hits the outer bottom: no inner bottom";
        EXPECT_LT(z, 0.012f) << "hits a lid at z = " << z;
    }
    // Sideways from the axis half way up: the inner wall 3-4 cm out, not a solid body.
    const auto wall = firstHit(cup, {0.0f, 0.0f, height / 2.0f}, -Eigen::Vector3f::UnitY());
    ASSERT_TRUE(wall.has_value());
    EXPECT_GT(*wall, 0.030f);
    EXPECT_LT(*wall, 0.038f);
    // The volume is that of a shell, far below the solid cylinder's.
    const double solid = M_PI * 0.038 * 0.038 * height;
    EXPECT_LT(signedVolume(cup), 0.4 * solid);
}

TEST(ProceduralMeshes, MetalIsShinyGreyAndTheToyIsRed) {
    for (const ObjectKind kind : {ObjectKind::Fork, ObjectKind::Spoon}) {
        const Material m = defaultMaterial(kind);
        EXPECT_GE(m.glossiness, 0.8f);
        EXPECT_LT(m.albedoRgb.maxCoeff() - m.albedoRgb.minCoeff(), 0.05f) << "not grey";
    }
    const Material toy = defaultMaterial(ObjectKind::Toy);
    EXPECT_GT(toy.albedoRgb.x(), 0.6f);
    EXPECT_LT(toy.albedoRgb.y(), 0.2f);
    EXPECT_LT(toy.albedoRgb.z(), 0.2f);
}

TEST(ProceduralMeshes, FlatwareIsThinButNotFlatOnTheTable) {
    for (const ObjectKind kind : {ObjectKind::Fork, ObjectKind::Spoon}) {
        const Mesh mesh = makeObjectMesh(kind);
        // Part of it touches the table and part is raised above it.
        int touching = 0, raised = 0;
        for (const auto& v : mesh.vertices) {
            if (v.z() < 0.0005f) ++touching;
            if (v.z() > 0.006f) ++raised;
        }
        EXPECT_GT(touching, 0) << kindName(kind);
        EXPECT_GT(raised, 0) << kindName(kind);
    }
}

}  // namespace
}  // namespace lasergrasp::core
