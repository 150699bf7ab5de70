#pragma once

// Design decision: the simulated RGB-D camera is a CPU z-buffer rasterizer written for the
// project, not VTK offscreen rendering. It needs no display (VTK here is built for X only, so
// offscreen VTK would need Xvfb even in headless tests and benchmarks), a given build renders
// the same scene to the same bits every time (no GPU driver in the loop), and one pass gives
// colour, metric depth and per-pixel object labels together, which the ground truth needs. The
// single laser ray per frame is cast against the meshes by hand (SceneRayCaster: Möller–Trumbore
// with a bounding-box test per object). Budget: render + noise + laser + ground truth well under
// 20 ms at 640x480 on one core, so the rasterizer transforms each vertex once, culls back faces,
// walks each triangle row by row over the exact span its edge functions allow, keeps only the
// nearest triangle per pixel (a visibility buffer), and shades every visible pixel once
// afterwards: normalised Blinn-Phong with perspective-correct normals, the lights' square roots
// and divisions four pixels at a time (OpenCV universal intrinsics), and a 256 x 256 shadow map
// of the objects per light.

#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "sensor/CameraIntrinsics.h"
#include "sim/Scene.h"

namespace lasergrasp::core {

/// The images of one render of a scene, all of the camera's size.
struct RenderOutput {
    cv::Mat color;   ///< CV_8UC3 BGR, sRGB
    cv::Mat depth;   ///< CV_32FC1 ideal metric z along the optical axis, NaN where no surface
    cv::Mat labels;  ///< CV_16UC1 object id, 0 = table or nothing
    /// CV_32FC1 |cos| of the angle between the surface normal and the viewing ray, 0 where no
    /// surface (the depth noise model drops grazing pixels).
    cv::Mat cosIncidence;
};

/// Renders a Scene as the simulated registered RGB-D camera sees it (pose scene.worldFromCamera).
class Rasterizer {
public:
    /// A rasterizer for a camera with these intrinsics.
    explicit Rasterizer(CameraIntrinsics intrinsics);

    /// Draws the table box and every object with its material, lit by the scene's point lights
    /// (objects cast shadows) and ambient term; pixels that see nothing get a dark background.
    /// Thread-safe (const). Triangles with bad indices or non-finite vertices are skipped, never
    /// read out of range.
    RenderOutput render(const Scene& scene) const;

    /// The camera this rasterizer renders for.
    const CameraIntrinsics& intrinsics() const { return intrinsics_; }

private:
    CameraIntrinsics intrinsics_;
    std::vector<float> rayX_;  ///< (u - cx) / fx per column: the pixel ray at depth 1
    std::vector<float> rayY_;  ///< (v - cy) / fy per row
    std::array<std::uint8_t, 4096> linearToSrgb_{};
};

}  // namespace lasergrasp::core
