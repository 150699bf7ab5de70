#include "sim/Rasterizer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include "sim/RayTriangle.h"
#include "sim/TableMesh.h"

namespace lasergrasp::core {

namespace {

constexpr float kNearM = 0.01f;  ///< near clipping plane: closer than any real sensor sees
constexpr int kWoodSize = 1024;  ///< texels per side, a power of two so that wrapping is a mask
constexpr float kWoodTexelM = 0.0015f;  ///< 1.5 m tile: larger than the table, no visible repeat
constexpr int kLutSize = 4096;

/// A multiplicative wood-grain factor around 1 (rows along world y, columns along world x):
/// growth rings bent by low-frequency noise plus fine streaks stretched along the grain. Made
/// once, from a fixed seed, so every render is identical.
const cv::Mat& woodTexture() {
    static const cv::Mat texture = [] {
        cv::RNG rng(0x5EEDu);
        cv::Mat coarse(10, 10, CV_32F);
        cv::Mat fine(kWoodSize, 48, CV_32F);
        rng.fill(coarse, cv::RNG::NORMAL, 0.0, 1.0);
        rng.fill(fine, cv::RNG::NORMAL, 0.0, 1.0);
        cv::Mat warp;
        cv::Mat streaks;
        cv::resize(coarse, warp, {kWoodSize, kWoodSize}, 0, 0, cv::INTER_CUBIC);
        cv::resize(fine, streaks, {kWoodSize, kWoodSize}, 0, 0, cv::INTER_CUBIC);
        cv::Mat out(kWoodSize, kWoodSize, CV_32F);
        constexpr float kRingSpacingM = 0.011f;
        for (int r = 0; r < kWoodSize; ++r) {
            for (int c = 0; c < kWoodSize; ++c) {
                const float phase = r * kWoodTexelM / kRingSpacingM + 0.9f * warp.at<float>(r, c);
                const float ring = std::sin(2.0f * float(CV_PI) * phase);
                out.at<float>(r, c) =
                    1.0f + 0.07f * ring * ring - 0.035f + 0.045f * streaks.at<float>(r, c);
            }
        }
        return out;
    }();
    return texture;
}

struct Surface {
    std::uint16_t label = 0;
    Material material;
    bool textured = false;
    int wholeExponent = -1;     ///< shininess when it is a whole number up to 4096, else -1
    float specularFrom = 1.0f;  ///< N.H below which the highlight adds < 1/4096 (skipped)

    Surface(std::uint16_t id, const Material& m, bool texture, float brightestLight)
        : label(id), material(m), textured(texture) {
        const float e = m.shininess;
        if (e >= 0.0f && e <= 4096.0f && e == std::floor(e)) wholeExponent = int(e);
        const float peak = m.glossiness * brightestLight * specularScale();
        if (peak > 1.0f / 4096.0f && e > 0.0f)
            specularFrom = std::pow(1.0f / (4096.0f * peak), 1.0f / e);
    }

    /// Normalised Blinn-Phong: (n + 8) / 8 keeps the reflected energy constant as the highlight
    /// narrows, so a sharp highlight is also brighter and saturates the sensor as real glossy
    /// plastic, ceramic and metal do, while a broad sheen (the table) stays faint.
    float specularScale() const { return (std::max(0.0f, material.shininess) + 8.0f) / 8.0f; }

    /// x^shininess for x in [specularFrom, 1]. Binary exponentiation for whole exponents (the
    /// usual Blinn-Phong values) is several times faster than powf, which otherwise took a
    /// quarter of the frame; above specularFrom no intermediate power becomes denormal.
    float specularPower(float x) const {
        if (wholeExponent < 0) return std::pow(x, material.shininess);
        float result = 1.0f;
        for (int e = wholeExponent; e > 0; e >>= 1) {
            if (e & 1) result *= x;
            x *= x;
        }
        return result;
    }
};

struct Triangle {
    int v0, v1, v2;
    int surface;
    bool smooth;             ///< has distinct vertex normals to interpolate; else flat
    Eigen::Vector3f normal;  ///< unit face normal, camera frame
};

struct ScreenVertex {
    float x, y, invZ;
};

/// Pixel position and inverse depth of a camera-frame point.
ScreenVertex project(const Eigen::Vector3f& p, const CameraIntrinsics& k) {
    const float invZ = 1.0f / p.z();
    return {float(k.fx) * p.x() * invZ + float(k.cx), float(k.fy) * p.y() * invZ + float(k.cy),
            invZ};
}

/// Everything of one frame in the camera frame: vertices transformed once per object.
struct FrameGeometry {
    std::vector<Eigen::Vector3f> positions;
    std::vector<Eigen::Vector3f> normals;
    std::vector<ScreenVertex> screen;  ///< valid only for vertices in front of the near plane
    std::vector<Triangle> triangles;   ///< front-facing, finite, valid indices only
    std::vector<Surface> surfaces;

    /// Adds a mesh; triangles facing up in the mesh frame (face normal z > 0.5) go to
    /// topSurface when it is >= 0, the others to surface.
    void addMesh(const Mesh& mesh, const Eigen::Isometry3f& cameraFromMesh,
                 const CameraIntrinsics& k, int surface, int topSurface) {
        const int base = int(positions.size());
        const int count = int(mesh.vertices.size());
        const Eigen::Matrix3f rotation = cameraFromMesh.linear();
        const Eigen::Vector3f translation = cameraFromMesh.translation();
        const bool smooth = mesh.normals.size() == mesh.vertices.size();
        for (int i = 0; i < count; ++i) {
            const Eigen::Vector3f p = rotation * mesh.vertices[i] + translation;
            positions.push_back(p);
            normals.push_back(smooth ? Eigen::Vector3f(rotation * mesh.normals[i])
                                     : Eigen::Vector3f::Zero());
            screen.push_back(project(p, k));
        }
        for (const Eigen::Vector3i& t : mesh.triangles) {
            if ((t.array() < 0).any() || (t.array() >= count).any()) continue;
            const Eigen::Vector3f& p0 = positions[base + t[0]];
            Eigen::Vector3f n = (positions[base + t[1]] - p0).cross(positions[base + t[2]] - p0);
            const float length = n.norm();
            if (!(length > 0.0f) || !std::isfinite(length)) continue;  // degenerate or NaN
            if (n.dot(p0) >= 0.0f) continue;  // back face: the camera sits at the origin
            n /= length;
            const bool top = topSurface >= 0 && (rotation.transpose() * n).z() > 0.5f;
            // Three equal vertex normals (a flat face: the table, boxes) need no interpolation.
            const bool curved = smooth && !(mesh.normals[t[0]] == mesh.normals[t[1]] &&
                                            mesh.normals[t[0]] == mesh.normals[t[2]]);
            triangles.push_back(
                {base + t[0], base + t[1], base + t[2], top ? topSurface : surface, curved, n});
        }
    }
};

/// Nearest triangle per pixel: inverse depth (0 = nothing) and triangle index (-1 = nothing).
struct VisibilityBuffer {
    int width;
    int height;
    std::vector<float> invZ;
    std::vector<int> triangle;

    VisibilityBuffer(int w, int h)
        : width(w), height(h), invZ(std::size_t(w) * h, 0.0f), triangle(std::size_t(w) * h, -1) {}

    /// Scan-converts one screen triangle (any winding). Pixel centres sit at integer
    /// coordinates (OpenCV convention). Each row is walked only over the exact interval where
    /// all three edge functions are non-negative, so large triangles (the table top) cost one
    /// step per covered pixel; inverse depth is affine in screen space, hence exact here.
    void rasterize(ScreenVertex a, ScreenVertex b, ScreenVertex c, int id) {
        double area = double(b.x - a.x) * (c.y - a.y) - double(c.x - a.x) * (b.y - a.y);
        if (!(std::abs(area) > 1e-9)) return;  // degenerate, or NaN
        if (area < 0.0) {
            std::swap(b, c);
            area = -area;
        }
        auto clampTo = [](double value, double hi) { return std::clamp(value, -1.0, hi + 1.0); };
        const int x0 = std::max(0, int(std::ceil(clampTo(std::min({a.x, b.x, c.x}), width))));
        const int x1 =
            std::min(width - 1, int(std::floor(clampTo(std::max({a.x, b.x, c.x}), width))));
        const int y0 = std::max(0, int(std::ceil(clampTo(std::min({a.y, b.y, c.y}), height))));
        const int y1 =
            std::min(height - 1, int(std::floor(clampTo(std::max({a.y, b.y, c.y}), height))));
        if (x0 > x1 || y0 > y1) return;

        struct Edge {
            double a, b, c;  // E(x, y) = a x + b y + c, >= 0 inside
        };
        auto edge = [](const ScreenVertex& p, const ScreenVertex& q) {
            return Edge{double(p.y) - q.y, double(q.x) - p.x,
                        double(p.x) * q.y - double(q.x) * p.y};
        };
        const std::array<Edge, 3> edges = {edge(b, c), edge(c, a), edge(a, b)};  // opposite a, b, c
        const std::array<double, 3> invZ3 = {a.invZ, b.invZ, c.invZ};
        double dzdx = 0.0, dzdy = 0.0, dz0 = 0.0;
        for (int i = 0; i < 3; ++i) {
            dzdx += edges[i].a * invZ3[i];
            dzdy += edges[i].b * invZ3[i];
            dz0 += edges[i].c * invZ3[i];
        }
        dzdx /= area;
        dzdy /= area;
        dz0 /= area;

        constexpr double kEps = 1e-5;  // inclusive edges: no cracks between neighbours
        for (int y = y0; y <= y1; ++y) {
            double lo = x0;
            double hi = x1;
            for (const Edge& e : edges) {
                const double k = e.b * y + e.c;
                if (e.a > 0.0) {
                    lo = std::max(lo, -k / e.a - kEps);
                } else if (e.a < 0.0) {
                    hi = std::min(hi, -k / e.a + kEps);
                } else if (k < -kEps) {
                    hi = -1.0;
                }
            }
            if (lo > hi) continue;
            const int xs = int(std::ceil(lo));
            const int xe = int(std::floor(hi));
            const float base = float(dz0 + dzdy * y + dzdx * xs);
            const float step = float(dzdx);
            float* zRow = invZ.data() + std::size_t(y) * width;
            int* idRow = triangle.data() + std::size_t(y) * width;
            for (int x = xs; x <= xe; ++x) {
                const float z = base + step * float(x - xs);
                if (z > zRow[x]) {
                    zRow[x] = z;
                    idRow[x] = id;
                }
            }
        }
    }
};

/// Draws a triangle, clipping it against the near plane first when it crosses it.
void drawTriangle(const FrameGeometry& g, int id, const CameraIntrinsics& k,
                  VisibilityBuffer& buffer) {
    const Triangle& t = g.triangles[id];
    const std::array<int, 3> v = {t.v0, t.v1, t.v2};
    int inFront = 0;
    for (int i : v) inFront += g.positions[i].z() >= kNearM ? 1 : 0;
    if (inFront == 3) {
        buffer.rasterize(g.screen[v[0]], g.screen[v[1]], g.screen[v[2]], id);
        return;
    }
    if (inFront == 0) return;
    // Sutherland–Hodgman against z = near: a triangle becomes a triangle or a quad.
    std::array<ScreenVertex, 4> polygon{};
    int n = 0;
    for (int i = 0; i < 3; ++i) {
        const Eigen::Vector3f& p = g.positions[v[i]];
        const Eigen::Vector3f& q = g.positions[v[(i + 1) % 3]];
        const bool pIn = p.z() >= kNearM;
        if (pIn) polygon[n++] = g.screen[v[i]];
        if (pIn != (q.z() >= kNearM)) {
            const float s = (kNearM - p.z()) / (q.z() - p.z());
            polygon[n++] = project(p + s * (q - p), k);
        }
    }
    for (int i = 1; i + 1 < n; ++i) buffer.rasterize(polygon[0], polygon[i], polygon[i + 1], id);
}

/// Depth of the objects as a light sees them, to darken what they hide from it. Rebuilt every
/// frame (objects may move) by the same rasterizer; only objects cast shadows (the table top
/// cannot shadow itself).
struct ShadowMap {
    static constexpr int kSize = 256;  ///< about 2 mm per texel over a tabletop of objects
    CameraIntrinsics k;
    Eigen::Isometry3f lightFromCamera;
    std::vector<float> depth;        ///< z in the light frame, +inf where no object
    static constexpr int kTile = 8;  ///< texels per side of an occupancy tile
    static constexpr int kTiles = kSize / kTile;
    int u0 = kSize, v0 = kSize, u1 = -1, v1 = -1;            ///< bounds of the texels objects cover
    float uLo = 0.0f, uHi = -1.0f, vLo = 0.0f, vHi = -1.0f;  ///< the same, widened for lookups
    /// Whether a tile or a texel next to it holds an object: most lit pixels fall on empty
    /// tiles and skip the four depth taps, which otherwise cost more than the lighting.
    std::vector<std::uint8_t> occupied;
    float bias = 0.0f;  ///< depth tolerance against self-shadowing ("shadow acne")

    /// The map of a light at lightWorld, or nullopt when no object can shadow anything (none,
    /// or the light sits among them).
    static std::optional<ShadowMap> build(const Scene& scene, const Eigen::Vector3d& lightWorld) {
        Eigen::AlignedBox3d box;
        for (const auto& object : scene.objects) {
            if (!object.mesh || object.mesh->vertices.empty()) continue;
            const Eigen::AlignedBox3d local(object.mesh->minCorner().cast<double>(),
                                            object.mesh->maxCorner().cast<double>());
            for (int c = 0; c < 8; ++c) {
                box.extend(object.worldFromObject *
                           local.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
            }
        }
        if (box.isEmpty()) return std::nullopt;
        const double radius = 0.5 * box.diagonal().norm();
        Eigen::Vector3d forward = box.center() - lightWorld;
        const double distance = forward.norm();
        if (!(distance > 1.05 * radius)) return std::nullopt;
        forward /= distance;
        const Eigen::Vector3d up =
            std::abs(forward.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
        const Eigen::Vector3d xAxis = up.cross(forward).normalized();
        Eigen::Isometry3d worldFromLight = Eigen::Isometry3d::Identity();
        worldFromLight.linear() << xAxis, forward.cross(xAxis), forward;
        worldFromLight.translation() = lightWorld;
        const Eigen::Isometry3f lightFromWorld = worldFromLight.inverse().cast<float>();

        ShadowMap map;
        const double focal = 0.5 * kSize / std::tan(std::asin(radius / distance));
        map.k = CameraIntrinsics{kSize, kSize, focal, focal, 0.5 * (kSize - 1), 0.5 * (kSize - 1)};
        map.lightFromCamera = lightFromWorld * scene.worldFromCamera.cast<float>();
        FrameGeometry g;
        for (const auto& object : scene.objects) {
            if (!object.mesh) continue;
            g.addMesh(*object.mesh, lightFromWorld * object.worldFromObject.cast<float>(), map.k, 0,
                      -1);
        }
        VisibilityBuffer buffer(kSize, kSize);
        for (int id = 0; id < int(g.triangles.size()); ++id) drawTriangle(g, id, map.k, buffer);
        map.depth.assign(std::size_t(kSize) * kSize, std::numeric_limits<float>::infinity());
        map.occupied.assign(std::size_t(kTiles) * kTiles, 0);
        for (int v = 0; v < kSize; ++v) {
            for (int u = 0; u < kSize; ++u) {
                const float invZ = buffer.invZ[std::size_t(v) * kSize + u];
                if (!(invZ > 0.0f)) continue;
                map.depth[std::size_t(v) * kSize + u] = 1.0f / invZ;
                map.u0 = std::min(map.u0, u);
                map.u1 = std::max(map.u1, u);
                map.v0 = std::min(map.v0, v);
                map.v1 = std::max(map.v1, v);
                // A bilinear lookup reads the texel and its right and lower neighbours.
                for (int tv = std::max(0, v - 1) / kTile; tv <= v / kTile; ++tv) {
                    for (int tu = std::max(0, u - 1) / kTile; tu <= u / kTile; ++tu) {
                        map.occupied[std::size_t(tv) * kTiles + tu] = 1;
                    }
                }
            }
        }
        map.uLo = float(map.u0 - 1);
        map.uHi = float(map.u1 + 1);
        map.vLo = float(map.v0 - 1);
        map.vHi = float(map.v1 + 1);
        map.bias = float(2.0 * distance / focal + 0.002);  // two texels' footprint plus 2 mm
        return map;
    }

    /// Fraction of the light that reaches a point at texel (u, v) and light-frame depth z:
    /// bilinear percentage-closer filtering of the four nearest texels, for a soft edge.
    float visibility(float u, float v, float z) const {
        if (!(u >= uLo && u <= uHi && v >= vLo && v <= vHi)) return 1.0f;
        const int iu = int(u + 1.0f) - 1;  // floor: u >= -1 here, and truncation is cheaper
        const int iv = int(v + 1.0f) - 1;
        const int tu = std::clamp(iu, 0, kSize - 1) / kTile;
        const int tv = std::clamp(iv, 0, kSize - 1) / kTile;
        if (!occupied[std::size_t(tv) * kTiles + tu]) return 1.0f;
        const float fu = u - float(iu);
        const float fv = v - float(iv);
        auto lit = [&](int x, int y) {
            if (x < 0 || y < 0 || x >= kSize || y >= kSize) return 1.0f;
            return z <= depth[std::size_t(y) * kSize + x] + bias ? 1.0f : 0.0f;
        };
        return (1.0f - fv) * ((1.0f - fu) * lit(iu, iv) + fu * lit(iu + 1, iv)) +
               fv * ((1.0f - fu) * lit(iu, iv + 1) + fu * lit(iu + 1, iv + 1));
    }
};

/// A point light in the camera frame.
struct CameraLight {
    Eigen::Vector3f position;
    float intensity;
    std::optional<ShadowMap> shadow;
};

/// The visible pixels of one image row in structure-of-arrays form, so that the lighting's
/// square roots and divisions, most of the frame time, run four pixels at a time with OpenCV's
/// universal intrinsics (SSE2 on x86-64, NEON on ARM). Those operations are exactly rounded, so
/// the images stay bit-for-bit deterministic.
struct RowShading {
    /// What one light does to each pixel of the row.
    struct PerLight {
        std::vector<float> lambert;     ///< max(N.L, 0)
        std::vector<float> halfwayCos;  ///< N.H, -1 where N.L <= 0
        std::vector<float> su, sv, sz;  ///< shadow-map texel and light-frame depth
    };

    int count = 0;
    std::vector<int> column;
    std::vector<const Surface*> surface;
    std::vector<Eigen::Vector3f> albedo;
    std::vector<float> px, py, pz;  ///< surface point, camera frame
    std::vector<float> nx, ny, nz;  ///< unit shading normal
    std::vector<float> cosView;     ///< |N.V|
    std::vector<PerLight> lights;

    RowShading(int width, int lightCount) : lights(lightCount) {
        const std::size_t n = std::size_t(width) + 4;  // room to pad to a multiple of 4
        column.resize(n);
        surface.resize(n);
        albedo.resize(n);
        for (auto* a : {&px, &py, &pz, &nx, &ny, &nz, &cosView}) a->resize(n);
        for (auto& l : lights) {
            for (auto* a : {&l.lambert, &l.halfwayCos, &l.su, &l.sv, &l.sz}) a->resize(n);
        }
    }

    void add(int u, const Eigen::Vector3f& p, const Eigen::Vector3f& n, const Eigen::Vector3f& a,
             const Surface* s) {
        column[count] = u;
        surface[count] = s;
        albedo[count] = a;
        px[count] = p.x();
        py[count] = p.y();
        pz[count] = p.z();
        nx[count] = n.x();
        ny[count] = n.y();
        nz[count] = n.z();
        ++count;
    }

    /// Fills cosView and the per-light values for the pixels added.
    void light(const std::vector<CameraLight>& cameraLights) {
        const int padded = (count + 3) & ~3;
        for (int k = count; k < padded; ++k) {  // a harmless point facing the camera
            px[k] = py[k] = nx[k] = ny[k] = 0.0f;
            pz[k] = 1.0f;
            nz[k] = -1.0f;
        }
        using cv::v_float32x4;
        auto all = [](float value) { return cv::v_setall_f32(value); };
        const v_float32x4 zero = cv::v_setzero_f32();
        const v_float32x4 one = all(1.0f);
        const v_float32x4 minusOne = all(-1.0f);
        for (int k = 0; k < padded; k += 4) {
            const v_float32x4 x = cv::v_load(&px[k]), y = cv::v_load(&py[k]),
                              z = cv::v_load(&pz[k]);
            const v_float32x4 mx = cv::v_load(&nx[k]), my = cv::v_load(&ny[k]),
                              mz = cv::v_load(&nz[k]);
            const v_float32x4 toEye = minusOne / cv::v_sqrt(x * x + y * y + z * z);
            const v_float32x4 vx = x * toEye, vy = y * toEye, vz = z * toEye;
            cv::v_store(&cosView[k], cv::v_abs(mx * vx + my * vy + mz * vz));
            for (std::size_t j = 0; j < cameraLights.size(); ++j) {
                const CameraLight& light = cameraLights[j];
                PerLight& out = lights[j];
                v_float32x4 lx = all(light.position.x()) - x;
                v_float32x4 ly = all(light.position.y()) - y;
                v_float32x4 lz = all(light.position.z()) - z;
                const v_float32x4 inv = one / cv::v_sqrt(lx * lx + ly * ly + lz * lz);
                lx = lx * inv;
                ly = ly * inv;
                lz = lz * inv;
                const v_float32x4 nl = mx * lx + my * ly + mz * lz;
                cv::v_store(&out.lambert[k], cv::v_max(nl, zero));
                const v_float32x4 hx = lx + vx, hy = ly + vy, hz = lz + vz;
                const v_float32x4 nh =
                    (mx * hx + my * hy + mz * hz) / cv::v_sqrt(hx * hx + hy * hy + hz * hz);
                cv::v_store(&out.halfwayCos[k], cv::v_select(nl > zero, nh, minusOne));
                if (!light.shadow) continue;
                const ShadowMap& map = *light.shadow;
                const Eigen::Matrix3f& r = map.lightFromCamera.linear();
                const Eigen::Vector3f t = map.lightFromCamera.translation();
                const v_float32x4 sx =
                    all(r(0, 0)) * x + all(r(0, 1)) * y + all(r(0, 2)) * z + all(t.x());
                const v_float32x4 sy =
                    all(r(1, 0)) * x + all(r(1, 1)) * y + all(r(1, 2)) * z + all(t.y());
                const v_float32x4 sz =
                    all(r(2, 0)) * x + all(r(2, 1)) * y + all(r(2, 2)) * z + all(t.z());
                const v_float32x4 invZ = one / sz;
                cv::v_store(&out.su[k], all(float(map.k.fx)) * sx * invZ + all(float(map.k.cx)));
                cv::v_store(&out.sv[k], all(float(map.k.fy)) * sy * invZ + all(float(map.k.cy)));
                cv::v_store(&out.sz[k], sz);
            }
        }
    }
};

}  // namespace

Rasterizer::Rasterizer(CameraIntrinsics intrinsics) : intrinsics_(intrinsics) {
    rayX_.resize(std::max(0, intrinsics_.width));
    rayY_.resize(std::max(0, intrinsics_.height));
    for (int u = 0; u < intrinsics_.width; ++u)
        rayX_[u] = float((u - intrinsics_.cx) / intrinsics_.fx);
    for (int v = 0; v < intrinsics_.height; ++v)
        rayY_[v] = float((v - intrinsics_.cy) / intrinsics_.fy);
    for (int i = 0; i < kLutSize; ++i) {
        const double c = double(i) / (kLutSize - 1);
        const double s = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
        linearToSrgb_[i] = cv::saturate_cast<std::uint8_t>(255.0 * s);
    }
    woodTexture();  // built here once rather than inside the first timed frame
}

RenderOutput Rasterizer::render(const Scene& scene) const {
    const int width = intrinsics_.width;
    const int height = intrinsics_.height;
    const Eigen::Isometry3f cameraFromWorld = scene.worldFromCamera.inverse().cast<float>();
    const Eigen::Isometry3f worldFromCamera = scene.worldFromCamera.cast<float>();

    float brightest = 0.0f;
    for (const auto& light : scene.lights) brightest = std::max(brightest, light.intensity);
    FrameGeometry g;
    g.surfaces.emplace_back(0, scene.table.material, true, brightest);   // top: wood texture
    g.surfaces.emplace_back(0, scene.table.material, false, brightest);  // sides and bottom
    g.addMesh(makeTableMesh(scene.table), cameraFromWorld, intrinsics_, 1, 0);
    for (const auto& object : scene.objects) {
        if (!object.mesh) continue;
        g.surfaces.emplace_back(std::uint16_t(object.id), object.material, false, brightest);
        g.addMesh(*object.mesh, cameraFromWorld * object.worldFromObject.cast<float>(), intrinsics_,
                  int(g.surfaces.size()) - 1, -1);
    }

    VisibilityBuffer buffer(width, height);
    for (int id = 0; id < int(g.triangles.size()); ++id) drawTriangle(g, id, intrinsics_, buffer);

    std::vector<CameraLight> lights;
    for (const auto& light : scene.lights) {
        lights.push_back({cameraFromWorld * light.positionWorld.cast<float>(), light.intensity,
                          ShadowMap::build(scene, light.positionWorld)});
    }
    const float* woodTexels = woodTexture().ptr<float>();  // continuous kWoodSize^2
    // Texel coordinates of a table point seen at depth z through the pixel ray r:
    // woodOrigin + z * woodFromRay * r, shifted by half a tile so that the wrap seam falls
    // outside a table up to 1.5 m wide, and by many whole tiles so that truncation floors.
    const Eigen::Matrix3f woodFromRay = worldFromCamera.linear() / kWoodTexelM;
    const Eigen::Vector2f woodOrigin = worldFromCamera.translation().head<2>() / kWoodTexelM +
                                       Eigen::Vector2f::Constant(64.5f * kWoodSize);
    constexpr float kWoodLimit = 129.0f * kWoodSize;
    auto toSrgb = [this](float c) {
        if (!(c > 0.0f)) return linearToSrgb_[0];  // also NaN
        if (c >= 1.0f) return linearToSrgb_[kLutSize - 1];
        return linearToSrgb_[int(c * (kLutSize - 1) + 0.5f)];
    };

    RenderOutput out;
    out.color.create(height, width, CV_8UC3);
    out.depth.create(height, width, CV_32FC1);
    out.labels.create(height, width, CV_16UC1);
    out.cosIncidence.create(height, width, CV_32FC1);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    RowShading row(width, int(lights.size()));
    for (int v = 0; v < height; ++v) {
        // A dim floor far below the table where nothing is hit, lighter toward the bottom.
        const float fade = height > 1 ? float(v) / float(height - 1) : 0.0f;
        const cv::Vec3b background(toSrgb(0.018f + 0.012f * fade), toSrgb(0.020f + 0.014f * fade),
                                   toSrgb(0.022f + 0.018f * fade));
        auto* colorRow = out.color.ptr<cv::Vec3b>(v);
        auto* depthRow = out.depth.ptr<float>(v);
        auto* labelRow = out.labels.ptr<std::uint16_t>(v);
        auto* cosRow = out.cosIncidence.ptr<float>(v);
        const std::size_t rowStart = std::size_t(v) * width;
        const float woodRowX = woodFromRay(0, 1) * rayY_[v] + woodFromRay(0, 2);
        const float woodRowY = woodFromRay(1, 1) * rayY_[v] + woodFromRay(1, 2);
        row.count = 0;
        for (int u = 0; u < width; ++u) {
            const int id = buffer.triangle[rowStart + u];
            if (id < 0) {
                colorRow[u] = background;
                depthRow[u] = nan;
                labelRow[u] = 0;
                cosRow[u] = 0.0f;
                continue;
            }
            const float z = 1.0f / buffer.invZ[rowStart + u];
            const Eigen::Vector3f ray(rayX_[u], rayY_[v], 1.0f);
            const Eigen::Vector3f point = z * ray;
            const Triangle& t = g.triangles[id];
            const Surface& surface = g.surfaces[t.surface];
            Eigen::Vector3f normal = t.normal;
            if (t.smooth) {
                const Eigen::Vector3f& p0 = g.positions[t.v0];
                const auto hit = intersectRayTrianglePlane<float>(
                    Eigen::Vector3f::Zero(), ray, p0, g.positions[t.v1], g.positions[t.v2]);
                if (hit) {
                    // Edge pixels may lie a hair outside the triangle: clamp to it.
                    const float b1 = std::clamp(hit->u, 0.0f, 1.0f);
                    const float b2 = std::clamp(hit->v, 0.0f, 1.0f - b1);
                    const Eigen::Vector3f& n0 = g.normals[t.v0];
                    const Eigen::Vector3f n =
                        n0 + b1 * (g.normals[t.v1] - n0) + b2 * (g.normals[t.v2] - n0);
                    const float length = n.norm();
                    if (length > 1e-6f) normal = n / length;  // NaN normals keep the face normal
                }
            }
            Eigen::Vector3f albedo = surface.material.albedoRgb;
            if (surface.textured) {
                const float tx = woodOrigin.x() + z * (woodFromRay(0, 0) * rayX_[u] + woodRowX);
                const float ty = woodOrigin.y() + z * (woodFromRay(1, 0) * rayX_[u] + woodRowY);
                const int col = int(std::clamp(tx, 0.0f, kWoodLimit)) & (kWoodSize - 1);
                const int texelRow = int(std::clamp(ty, 0.0f, kWoodLimit)) & (kWoodSize - 1);
                albedo *= woodTexels[texelRow * kWoodSize + col];
            }
            depthRow[u] = z;
            labelRow[u] = surface.label;
            row.add(u, point, normal, albedo, &surface);
        }
        row.light(lights);
        for (int k = 0; k < row.count; ++k) {
            const Surface& surface = *row.surface[k];
            const float gloss = surface.material.glossiness;
            float diffuse = 0.0f;
            float specular = 0.0f;
            for (std::size_t j = 0; j < lights.size(); ++j) {
                const RowShading::PerLight& l = row.lights[j];
                if (!(l.lambert[k] > 0.0f)) continue;
                const float visible = lights[j].shadow
                                          ? lights[j].shadow->visibility(l.su[k], l.sv[k], l.sz[k])
                                          : 1.0f;
                const float received = lights[j].intensity * visible;
                diffuse += received * l.lambert[k];
                if (gloss > 0.0f && l.halfwayCos[k] > surface.specularFrom) {
                    specular += received * surface.specularPower(l.halfwayCos[k]);
                }
            }
            specular *= gloss * surface.specularScale();
            // White highlights: a dielectric reflects the light's colour, not its own, so strong
            // highlights wash out to near-white (the paper's "strong reflective regions").
            const Eigen::Vector3f rgb =
                (scene.ambient + diffuse) * row.albedo[k] + Eigen::Vector3f::Constant(specular);
            const int u = row.column[k];
            colorRow[u] = cv::Vec3b(toSrgb(rgb.z()), toSrgb(rgb.y()), toSrgb(rgb.x()));
            cosRow[u] = row.cosView[k];
        }
    }
    return out;
}

}  // namespace lasergrasp::core
