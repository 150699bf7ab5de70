#include "sim/ProceduralMeshes.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>

#include "common/MeshLoader.h"

namespace lasergrasp::core {

namespace {

using Vec2 = Eigen::Vector2f;
using Vec3 = Eigen::Vector3f;

constexpr float kPi = 3.14159265358979f;

/// A closed loop of points, or a single point (a pole, where a surface closes on itself).
using Ring = std::vector<Vec3>;

/// Appends a strip joining consecutive rows of points with fresh vertices, so that the strip's
/// normals stay independent of its neighbours (a sharp crease at the strip's border).
/// Triangles face the side given by (direction along a row) x (direction from row to row).
/// closedRows joins each row's last point back to its first.
void appendStrip(Mesh& mesh, const std::vector<Ring>& rows, bool closedRows = true) {
    std::vector<int> first;
    for (const Ring& row : rows) {
        first.push_back(static_cast<int>(mesh.vertices.size()));
        mesh.vertices.insert(mesh.vertices.end(), row.begin(), row.end());
    }
    for (size_t i = 0; i + 1 < rows.size(); ++i) {
        const int a = first[i];
        const int b = first[i + 1];
        const int na = static_cast<int>(rows[i].size());
        const int nb = static_cast<int>(rows[i + 1].size());
        const int n = std::max(na, nb);
        const int quads = closedRows ? n : n - 1;
        for (int j = 0; j < quads; ++j) {
            const int j1 = (j + 1) % n;
            if (na == 1) {
                mesh.triangles.emplace_back(a, b + j1, b + j);
            } else if (nb == 1) {
                mesh.triangles.emplace_back(a + j, a + j1, b);
            } else {
                mesh.triangles.emplace_back(a + j, a + j1, b + j1);
                mesh.triangles.emplace_back(a + j, b + j1, b + j);
            }
        }
    }
}

/// Appends src to dst.
void append(Mesh& dst, const Mesh& src) {
    const int offset = static_cast<int>(dst.vertices.size());
    dst.vertices.insert(dst.vertices.end(), src.vertices.begin(), src.vertices.end());
    for (const auto& t : src.triangles) dst.triangles.emplace_back((t.array() + offset).matrix());
}

/// Applies an orientation-preserving transform to the vertices (normals are recomputed later).
Mesh transformed(Mesh mesh, const Eigen::Affine3f& transform) {
    for (auto& v : mesh.vertices) v = transform * v;
    return mesh;
}

/// Moves every vertex by a smooth deformation (bending, tapering) of the whole object.
void deform(Mesh& mesh, const std::function<Vec3(const Vec3&)>& f) {
    for (auto& v : mesh.vertices) v = f(v);
}

/// One smooth piece of a profile of revolution: points (radius, z), radius >= 0 (0 = on the
/// axis). The solid lies to the left of the direction of travel in the (radius, z) plane.
using Profile = std::vector<Vec2>;

/// Revolves profile pieces about the z axis; each piece gets its own vertices, so the joints
/// between pieces are sharp creases (a cup's bottom edge) and each piece is smooth.
Mesh revolve(const std::vector<Profile>& pieces, int segments) {
    Mesh mesh;
    for (const Profile& piece : pieces) {
        std::vector<Ring> rings;
        for (const Vec2& p : piece) {
            if (p.x() <= 0.0f) {
                rings.push_back({Vec3(0.0f, 0.0f, p.y())});
                continue;
            }
            Ring ring;
            for (int k = 0; k < segments; ++k) {
                const float a = 2.0f * kPi * static_cast<float>(k) / static_cast<float>(segments);
                ring.emplace_back(p.x() * std::cos(a), p.x() * std::sin(a), p.y());
            }
            rings.push_back(std::move(ring));
        }
        appendStrip(mesh, rings);
    }
    return mesh;
}

/// An ellipsoid with the given semi-axes around centre: a revolved half circle, then scaled.
Mesh ellipsoid(const Vec3& semiAxes, const Vec3& centre, int segments = 32) {
    Profile halfCircle;
    const int steps = segments / 2;
    for (int i = 0; i <= steps; ++i) {
        const float phi = kPi * static_cast<float>(i) / static_cast<float>(steps);
        halfCircle.emplace_back(std::sin(phi), -std::cos(phi));
    }
    return transformed(revolve({halfCircle}, segments),
                       Eigen::Translation3f(centre) * Eigen::Scaling(semiAxes));
}

/// A closed tube of circular cross-section along a polyline, with flat end caps. Frames are
/// parallel-transported along the path so the tube does not twist.
Mesh sweepTube(const std::vector<Vec3>& path, const std::vector<float>& radii, int sides) {
    const size_t n = path.size();
    std::vector<Ring> rings;
    Vec3 normal = Vec3::Zero();
    for (size_t i = 0; i < n; ++i) {
        const Vec3 tangent = (path[std::min(i + 1, n - 1)] - path[i > 0 ? i - 1 : 0]).normalized();
        // Any direction not parallel to the first tangent starts the frame.
        if (i == 0) normal = std::abs(tangent.z()) < 0.9f ? Vec3::UnitZ() : Vec3::UnitX();
        normal = (normal - normal.dot(tangent) * tangent).normalized();
        const Vec3 binormal = tangent.cross(normal);
        Ring ring;
        for (int k = 0; k < sides; ++k) {
            const float a = 2.0f * kPi * static_cast<float>(k) / static_cast<float>(sides);
            ring.push_back(path[i] + radii[i] * (std::cos(a) * normal + std::sin(a) * binormal));
        }
        rings.push_back(std::move(ring));
    }
    Mesh mesh;
    appendStrip(mesh, {{path.front()}, rings.front()});
    appendStrip(mesh, rings);
    appendStrip(mesh, {rings.back(), {path.back()}});
    return mesh;
}

/// Triangulates a simple counter-clockwise polygon by ear clipping. Written by hand because none
/// of our libraries exposes polygon triangulation (OpenCV's Subdiv2D is unconstrained Delaunay).
std::vector<Eigen::Vector3i> triangulatePolygon(const std::vector<Vec2>& polygon) {
    const auto cross = [](const Vec2& a, const Vec2& b, const Vec2& c) {
        return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    };
    std::vector<int> left(polygon.size());
    std::iota(left.begin(), left.end(), 0);
    std::vector<Eigen::Vector3i> triangles;
    while (left.size() > 3) {
        bool clipped = false;
        for (size_t i = 0; i < left.size() && !clipped; ++i) {
            const int p = left[(i + left.size() - 1) % left.size()];
            const int c = left[i];
            const int q = left[(i + 1) % left.size()];
            const Vec2& a = polygon[p];
            const Vec2& b = polygon[c];
            const Vec2& d = polygon[q];
            if (cross(a, b, d) <= 0.0f) continue;  // reflex or flat corner: not an ear
            const bool blocked = std::any_of(left.begin(), left.end(), [&](int k) {
                if (k == p || k == c || k == q) return false;
                const Vec2& x = polygon[k];
                return cross(a, b, x) >= 0.0f && cross(b, d, x) >= 0.0f && cross(d, a, x) >= 0.0f;
            });
            if (blocked) continue;
            triangles.emplace_back(p, c, q);
            left.erase(left.begin() + static_cast<std::ptrdiff_t>(i));
            clipped = true;
        }
        if (!clipped) throw std::logic_error("triangulatePolygon: outline is not simple and CCW");
    }
    triangles.emplace_back(left[0], left[1], left[2]);
    return triangles;
}

/// A prism: a simple counter-clockwise outline in the xy plane extruded from z = 0 to height.
/// The side walls are split at corners sharper than 40 degrees so that they stay sharp.
Mesh extrude(const std::vector<Vec2>& outline, float height) {
    const size_t n = outline.size();
    const auto at = [&](size_t i, float z) {
        return Vec3(outline[i % n].x(), outline[i % n].y(), z);
    };
    std::vector<size_t> corners;
    for (size_t i = 0; i < n; ++i) {
        const Vec2 in = (outline[i] - outline[(i + n - 1) % n]).normalized();
        const Vec2 out = (outline[(i + 1) % n] - outline[i]).normalized();
        if (in.dot(out) < std::cos(40.0f * kPi / 180.0f)) corners.push_back(i);
    }
    Mesh mesh;
    if (corners.empty()) {
        Ring bottom, top;
        for (size_t i = 0; i < n; ++i) {
            bottom.push_back(at(i, 0.0f));
            top.push_back(at(i, height));
        }
        appendStrip(mesh, {bottom, top});
    }
    for (size_t c = 0; c < corners.size(); ++c) {
        const size_t from = corners[c];
        const size_t to = c + 1 < corners.size() ? corners[c + 1] : corners[0] + n;
        Ring bottom, top;
        for (size_t i = from; i <= to; ++i) {
            bottom.push_back(at(i, 0.0f));
            top.push_back(at(i, height));
        }
        appendStrip(mesh, {bottom, top}, false);
    }
    const auto caps = triangulatePolygon(outline);
    for (const float z : {0.0f, height}) {
        const int offset = static_cast<int>(mesh.vertices.size());
        for (size_t i = 0; i < n; ++i) mesh.vertices.push_back(at(i, z));
        for (const auto& t : caps) {
            const Eigen::Vector3i shifted = (t.array() + offset).matrix();
            // Bottom faces down: reverse its winding.
            mesh.triangles.push_back(
                z > 0.0f ? shifted : Eigen::Vector3i(shifted[0], shifted[2], shifted[1]));
        }
    }
    return mesh;
}

/// An axis-aligned box with the given size, its bottom face centred at bottomCentre.
Mesh box(const Vec3& size, const Vec3& bottomCentre) {
    const float hx = size.x() / 2.0f;
    const float hy = size.y() / 2.0f;
    const std::vector<Vec2> rectangle = {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}};
    return transformed(extrude(rectangle, size.z()),
                       Eigen::Affine3f(Eigen::Translation3f(bottomCentre)));
}

/// Smooth interpolation through (x, value) control points sorted by x: eased (smoothstep)
/// between neighbours, constant outside.
float smoothInterpolate(const std::vector<Vec2>& controls, float x) {
    if (x <= controls.front().x()) return controls.front().y();
    for (size_t i = 1; i < controls.size(); ++i) {
        if (x > controls[i].x()) continue;
        const float t = (x - controls[i - 1].x()) / (controls[i].x() - controls[i - 1].x());
        const float s = t * t * (3.0f - 2.0f * t);
        return controls[i - 1].y() + s * (controls[i].y() - controls[i - 1].y());
    }
    return controls.back().y();
}

/// The outline of a flat utensil symmetric about the x axis: a half-width profile
/// (x, half-width) from the rounded handle end at x = 0 to its last control point, then farEnd
/// (the points that close the outline at large x, from -y to +y), then back on the mirror side.
std::vector<Vec2> utensilOutline(const std::vector<Vec2>& halfWidths,
                                 const std::vector<Vec2>& farEnd) {
    const float endRadius = halfWidths.front().y();
    const float length = halfWidths.back().x();
    std::vector<Vec2> side;        // the -y side, from the handle end's tip to the far end
    for (int i = 0; i < 6; ++i) {  // the round handle end: a quarter ellipse
        const float a = 0.5f * kPi * static_cast<float>(i) / 6.0f;
        side.emplace_back(halfWidths.front().x() * (1.0f - std::cos(a)), -endRadius * std::sin(a));
    }
    const float step = 0.004f;
    for (float x = halfWidths.front().x(); x < length - step / 2.0f; x += step) {
        side.emplace_back(x, -smoothInterpolate(halfWidths, x));
    }
    side.emplace_back(length, -halfWidths.back().y());
    std::vector<Vec2> outline = side;
    outline.insert(outline.end(), farEnd.begin(), farEnd.end());
    for (auto it = side.rbegin(); it + 1 != side.rend(); ++it)
        outline.emplace_back(it->x(), -it->y());
    return outline;
}

Mesh makeBall() {
    const float r = 0.0325f;  // a tennis ball: 6.5 cm
    return ellipsoid(Vec3::Constant(r), Vec3(0.0f, 0.0f, r));
}

Mesh makeOrange() {
    const Vec3 semi(0.0375f, 0.0375f, 0.0345f);  // 7.5 cm wide, a little flattened at the poles
    return ellipsoid(semi, Vec3(0.0f, 0.0f, semi.z()));
}

Mesh makeBanana() {
    // The centre line is a circular arc in the table plane whose ends curl up a little; the
    // tube swells from a blunt tip to 3.5 cm and narrows into the stem.
    const float arcLength = 0.19f;
    const float arcRadius = 0.15f;
    const float maxRadius = 0.0175f;
    const float tipRadius = 0.0045f;
    const float endLift = 0.012f;
    const int samples = 40;
    std::vector<Vec3> path;
    std::vector<float> radii;
    for (int i = 0; i < samples; ++i) {
        const float u = static_cast<float>(i) / static_cast<float>(samples - 1);
        const float a = (u - 0.5f) * arcLength / arcRadius;
        const float swell = u < 0.9f ? std::sin(kPi * u / 0.9f) : 0.0f;
        const float body = maxRadius * std::sqrt(std::max(0.0f, swell));
        const float r = std::max(body, tipRadius);
        const float lift = endLift * (2.0f * u - 1.0f) * (2.0f * u - 1.0f);
        path.emplace_back(arcRadius * std::sin(a), arcRadius * (1.0f - std::cos(a)), r + lift);
        radii.push_back(r);
    }
    Mesh mesh = sweepTube(path, radii, 16);
    restOnTable(mesh);
    return mesh;
}

Mesh makeCup() {
    // A slightly tapered mug: 8 cm across the rim, 9.5 cm high, 4 mm wall, 7 mm bottom, with a
    // rounded rim. The z axis is the mug's axis; the handle points along +x.
    const float rTop = 0.040f;
    const float rBottom = 0.036f;
    const float height = 0.095f;
    const float wall = 0.004f;
    const float bottom = 0.007f;
    const float rimZ = height - wall / 2.0f;
    const auto outerRadius = [&](float z) { return rBottom + (rTop - rBottom) * z / rimZ; };
    Profile walls;  // outer wall up, over the rim, inner wall down
    const int wallSteps = 8;
    for (int i = 0; i <= wallSteps; ++i) {
        const float z = rimZ * static_cast<float>(i) / wallSteps;
        walls.emplace_back(outerRadius(z), z);
    }
    for (int i = 1; i < 6; ++i) {
        const float a = kPi * static_cast<float>(i) / 6.0f;
        walls.emplace_back(rTop - wall / 2.0f + wall / 2.0f * std::cos(a),
                           rimZ + wall / 2.0f * std::sin(a));
    }
    for (int i = wallSteps; i >= 0; --i) {
        const float z = bottom + (rimZ - bottom) * static_cast<float>(i) / wallSteps;
        walls.emplace_back(outerRadius(z) - wall, z);
    }
    const Profile outerBottom = {{0.0f, 0.0f}, {rBottom, 0.0f}};
    const Profile innerBottom = {walls.back(), {0.0f, bottom}};
    Mesh mesh = revolve({outerBottom, walls, innerBottom}, 40);

    // The handle: a half ellipse in the xz plane whose ends sit in the middle of the wall,
    // leaving and entering it horizontally so that the end caps are hidden in the wall.
    const float zTop = 0.075f;
    const float zLow = 0.025f;
    const float zMid = (zTop + zLow) / 2.0f;
    const float xWall = outerRadius(zMid) - wall / 2.0f;
    const int samples = 32;
    std::vector<Vec3> path;
    for (int i = 0; i < samples; ++i) {
        const float a = kPi / 2.0f - kPi * static_cast<float>(i) / static_cast<float>(samples - 1);
        path.emplace_back(xWall + 0.028f * std::cos(a), 0.0f, zMid + (zTop - zMid) * std::sin(a));
    }
    append(mesh, sweepTube(path, std::vector<float>(path.size(), 0.005f), 12));
    return mesh;
}

Mesh makeFork() {
    // 19 cm: a 10 cm handle, a narrow neck, a head 2.5 cm wide with four 4 cm tines, 3 mm thick.
    const float tineBase = 0.150f;
    const float tineTip = 0.192f;
    const float headHalf = 0.0125f;
    const float tine = 0.0035f;
    const float gap = (2.0f * headHalf - 4.0f * tine) / 3.0f;
    std::vector<Vec2> tines;  // from -y to +y across the tips and down into the gaps
    for (int k = 0; k < 4; ++k) {
        const float y0 = -headHalf + static_cast<float>(k) * (tine + gap);
        if (k > 0) tines.emplace_back(tineBase, y0);
        tines.emplace_back(tineTip - 0.002f, y0);
        tines.emplace_back(tineTip, y0 + tine / 2.0f);
        tines.emplace_back(tineTip - 0.002f, y0 + tine);
        if (k < 3) tines.emplace_back(tineBase, y0 + tine);
    }
    const std::vector<Vec2> halfWidths = {{0.012f, 0.0065f},
                                          {0.085f, 0.0055f},
                                          {0.115f, 0.0022f},
                                          {0.135f, 0.0085f},
                                          {tineBase, headHalf}};
    Mesh mesh = extrude(utensilOutline(halfWidths, tines), 0.003f);
    // The neck is raised and the tines curl up, as a real fork lies on a table.
    deform(mesh, [&](const Vec3& v) {
        const float neck = 0.008f * std::exp(-std::pow((v.x() - 0.10f) / 0.035f, 2.0f));
        const float curl =
            v.x() > tineBase ? 0.004f * std::pow((v.x() - tineBase) / 0.042f, 2.0f) : 0.0f;
        return Vec3(v.x(), v.y(), v.z() + neck + curl);
    });
    restOnTable(mesh);
    return mesh;
}

Mesh makeSpoon() {
    // 17 cm: a handle rising from the table to the rim of an elliptical 6 x 4 cm bowl 1.1 cm deep.
    const float bowlHalfLength = 0.030f;
    const float bowlHalfWidth = 0.020f;
    const float depth = 0.011f;
    const float shell = 0.002f;
    const float handleEnd = 0.116f;
    const int steps = 10;
    Profile outer, inner;
    for (int i = 0; i <= steps; ++i) {
        const float phi = 0.5f * kPi * static_cast<float>(i) / steps;
        outer.emplace_back(bowlHalfWidth * std::sin(phi), depth * (1.0f - std::cos(phi)));
        inner.emplace_back((bowlHalfWidth - shell) * std::sin(phi),
                           shell + (depth - shell) * (1.0f - std::cos(phi)));
    }
    std::reverse(inner.begin(), inner.end());
    const Profile rim = {outer.back(), inner.front()};
    const float bowlCentre = handleEnd - 0.006f + bowlHalfLength;
    Mesh mesh = transformed(revolve({outer, rim, inner}, 40),
                            Eigen::Translation3f(bowlCentre, 0.0f, 0.0f) *
                                Eigen::Scaling(bowlHalfLength / bowlHalfWidth, 1.0f, 1.0f));
    const std::vector<Vec2> halfWidths = {
        {0.010f, 0.0065f}, {0.060f, 0.0055f}, {0.100f, 0.0030f}, {handleEnd, 0.0035f}};
    const float thickness = 0.0025f;
    Mesh handle = extrude(utensilOutline(halfWidths, {}), thickness);
    deform(handle, [&](const Vec3& v) {
        const float t = std::clamp((v.x() - 0.02f) / 0.085f, 0.0f, 1.0f);
        return Vec3(v.x(), v.y(), v.z() + (depth - thickness) * t * t * (3.0f - 2.0f * t));
    });
    append(mesh, handle);
    restOnTable(mesh);
    return mesh;
}

Mesh makeMouse() {
    // A computer mouse shell 11 x 6 x 3.5 cm: a revolved rounded dome, stretched to an ellipse,
    // highest toward the back (-x) and slightly narrower at the buttons (+x).
    Profile dome;
    const int steps = 12;
    for (int i = 0; i <= steps; ++i) {
        const float phi = 0.5f * kPi * static_cast<float>(i) / steps;
        // max(): cos(pi/2) is a tiny negative float, whose root would be NaN.
        dome.emplace_back(std::sqrt(std::max(0.0f, std::cos(phi))), std::pow(std::sin(phi), 0.8f));
    }
    const Profile base = {{0.0f, 0.0f}, {1.0f, 0.0f}};
    const float halfLength = 0.055f;
    Mesh mesh = transformed(revolve({base, dome}, 40),
                            Eigen::Affine3f(Eigen::Scaling(halfLength, 0.030f, 0.035f)));
    deform(mesh, [&](const Vec3& v) {
        const float s = (v.x() + 0.015f) / halfLength;
        return Vec3(v.x(), v.y() * (1.0f - 0.08f * v.x() / halfLength),
                    v.z() * (1.0f - 0.25f * s * s));
    });
    restOnTable(mesh);
    return mesh;
}

Mesh makeToy() {
    // A toy robot about 10.5 cm high: box legs, torso and arms, a ball head with an antenna.
    Mesh mesh;
    for (const float side : {-1.0f, 1.0f}) {
        append(mesh, box({0.020f, 0.018f, 0.035f}, {0.0f, side * 0.012f, 0.0f}));
        append(mesh, box({0.014f, 0.012f, 0.032f}, {0.0f, side * 0.031f, 0.035f}));
    }
    append(mesh, box({0.030f, 0.048f, 0.036f}, {0.0f, 0.0f, 0.033f}));
    append(mesh, ellipsoid(Vec3::Constant(0.016f), {0.0f, 0.0f, 0.080f}));
    append(mesh, sweepTube({{0.0f, 0.0f, 0.094f}, {0.0f, 0.0f, 0.101f}}, {0.0015f, 0.0015f}, 8));
    append(mesh, ellipsoid(Vec3::Constant(0.0035f), {0.0f, 0.0f, 0.102f}, 12));
    restOnTable(mesh);
    return mesh;
}

}  // namespace

Mesh makeObjectMesh(ObjectKind kind) {
    Mesh mesh;
    switch (kind) {
        case ObjectKind::Banana:
            mesh = makeBanana();
            break;
        case ObjectKind::Orange:
            mesh = makeOrange();
            break;
        case ObjectKind::Ball:
            mesh = makeBall();
            break;
        case ObjectKind::Toy:
            mesh = makeToy();
            break;
        case ObjectKind::Mouse:
            mesh = makeMouse();
            break;
        case ObjectKind::Cup:
            mesh = makeCup();
            break;
        case ObjectKind::Fork:
            mesh = makeFork();
            break;
        case ObjectKind::Spoon:
            mesh = makeSpoon();
            break;
    }
    mesh.computeNormals();
    return mesh;
}

Mesh makeHandMesh() {
    Mesh hand = ellipsoid(Vec3(0.02f, 0.045f, 0.05f), Vec3::Zero());
    append(hand,
           sweepTube({Vec3(0.01f, 0.0f, 0.03f), Vec3(0.12f, 0.0f, 0.14f), Vec3(0.26f, 0.0f, 0.26f)},
                     {0.028f, 0.032f, 0.035f}, 16));
    hand.computeNormals();
    return hand;
}

Material handMaterial() {
    return {{0.80f, 0.55f, 0.42f}, 0.15f, 20.0f};
}

Material defaultMaterial(ObjectKind kind) {
    // Linear RGB albedo; metal gets a strong sharp highlight (the paper's reflective regions).
    const Material steel{{0.60f, 0.60f, 0.62f}, 0.9f, 200.0f};
    switch (kind) {
        case ObjectKind::Banana:
            return {{0.92f, 0.78f, 0.18f}, 0.12f, 15.0f};
        case ObjectKind::Orange:
            return {{0.95f, 0.42f, 0.05f}, 0.30f, 30.0f};
        case ObjectKind::Ball:
            return {{0.72f, 0.85f, 0.15f}, 0.05f, 8.0f};  // tennis felt
        case ObjectKind::Toy:
            return {{0.85f, 0.07f, 0.06f}, 0.30f, 40.0f};  // red plastic
        case ObjectKind::Mouse:
            return {{0.06f, 0.06f, 0.07f}, 0.35f, 50.0f};
        case ObjectKind::Cup:
            return {{0.12f, 0.28f, 0.70f}, 0.60f, 80.0f};  // blue ceramic
        case ObjectKind::Fork:
        case ObjectKind::Spoon:
            return steel;
    }
    return Material{};
}

}  // namespace lasergrasp::core
