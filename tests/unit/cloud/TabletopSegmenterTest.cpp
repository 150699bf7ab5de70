#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "cloud/TabletopSegmenter.h"
#include "sim/SceneLoader.h"
#include "sim/SimulatedSource.h"

using namespace lasergrasp::core;

namespace {

constexpr double kCameraHeight = 0.5;
constexpr double kTilt = 0.8;

/// The world up axis seen by the camera tilted down by `tilt` radians.
Eigen::Vector3d upAxis(double tilt) {
    return {0.0, -std::cos(tilt), -std::sin(tilt)};
}

/// Depth of a horizontal table seen by a camera tilted down by `tilt` radians, `height` above.
Frame tableFrame(double height = kCameraHeight, double tilt = kTilt) {
    Frame f;
    f.color = cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 110, 140));
    f.depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
    // Plane n . p = height in the camera frame, with n the world up axis seen by the camera.
    const Eigen::Vector3d up = upAxis(tilt);
    for (int v = 0; v < 480; ++v) {
        for (int u = 0; u < 640; ++u) {
            const Eigen::Vector3d ray = f.intrinsics.unproject(u, v, 1.0);
            const double denom = -up.dot(ray);
            if (denom > 1e-6) f.depth.at<float>(v, u) = float(height / denom);
        }
    }
    return f;
}

/// Puts a box-shaped object of constant depth in front of the table in an image rectangle.
void addBlock(Frame& f, const cv::Rect& r, double shift) {
    for (int v = r.y; v < r.y + r.height; ++v) {
        for (int u = r.x; u < r.x + r.width; ++u) f.depth.at<float>(v, u) -= float(shift);
    }
}

/// Raises the surface seen in an image rectangle to `h` metres above the table of tableFrame().
void raise(Frame& f, const cv::Rect& r, double h) {
    const Eigen::Vector3d up = upAxis(kTilt);
    for (int v = r.y; v < r.y + r.height; ++v) {
        for (int u = r.x; u < r.x + r.width; ++u) {
            const double denom = -up.dot(f.intrinsics.unproject(u, v, 1.0));
            f.depth.at<float>(v, u) = float((kCameraHeight - h) / denom);
        }
    }
}

/// Gaussian depth noise of a structured-light camera at half a metre (1.5 mm).
void addNoise(Frame& f) {
    cv::Mat noise(f.depth.size(), CV_32FC1);
    cv::RNG(7).fill(noise, cv::RNG::NORMAL, 0.0, 0.0015);
    f.depth += noise;
}

/// The table with a larger block at (200, 250) and a smaller one at (smallX, 220), with the
/// sensor's noise drawn from `noiseSeed`.
Frame twoBlocks(int smallX = 400, int noiseSeed = 7) {
    Frame f = tableFrame();
    addBlock(f, {200, 250, 40, 50}, 0.05);
    addBlock(f, {smallX, 220, 30, 30}, 0.04);
    cv::Mat noise(f.depth.size(), CV_32FC1);
    cv::RNG(std::uint64_t(noiseSeed)).fill(noise, cv::RNG::NORMAL, 0.0, 0.0015);
    f.depth += noise;
    return f;
}

double coveredShare(const cv::Rect& box, const cv::Rect& part) {
    return double((box & part).area()) / part.area();
}

}  // namespace

TEST(TabletopSegmenter, FindsTheTableAndTwoBlocksWithTheirImageBoxes) {
    Frame f = tableFrame();
    addBlock(f, {200, 250, 40, 50}, 0.05);
    addBlock(f, {400, 220, 30, 30}, 0.04);
    const TabletopSegmentation s = TabletopSegmenter().segment(f);
    ASSERT_TRUE(s.planeFound) << s.status;
    ASSERT_EQ(s.clusters.size(), 2u) << s.status;
    EXPECT_EQ(s.status, "2 objects on the table");
    for (const cv::Rect truth : {cv::Rect(200, 250, 40, 50), cv::Rect(400, 220, 30, 30)}) {
        double best = 0;
        for (const auto& c : s.clusters) {
            best = std::max(best, double((c.box & truth).area()) / (c.box | truth).area());
        }
        EXPECT_GT(best, 0.7) << "no cluster box matches " << truth;
    }
    EXPECT_GE(s.timings.size(), 4u);
}

TEST(TabletopSegmenter, AllNanDepthSaysSo) {
    Frame f = tableFrame();
    f.depth.setTo(std::numeric_limits<float>::quiet_NaN());
    const auto s = TabletopSegmenter().segment(f);
    EXPECT_FALSE(s.planeFound);
    EXPECT_TRUE(s.clusters.empty());
    EXPECT_EQ(s.status, "no valid depth in the working range");
}

TEST(TabletopSegmenter, APlaneOnlyHasNoObjects) {
    const auto s = TabletopSegmenter().segment(tableFrame());
    EXPECT_TRUE(s.planeFound);
    EXPECT_TRUE(s.clusters.empty());
    EXPECT_EQ(s.status, "table found, no objects on it");
}

TEST(TabletopSegmenter, NoDominantPlaneIsReported) {
    Frame f = tableFrame();
    cv::RNG rng(3);
    rng.fill(f.depth, cv::RNG::UNIFORM, 0.4, 1.5);  // a cloud of noise: no plane holds 20%
    const auto s = TabletopSegmenter().segment(f);
    EXPECT_FALSE(s.planeFound);
    EXPECT_EQ(s.status, "no table plane found");
}

TEST(TabletopSegmenter, FindsEveryObjectOfTheSimulatedDemoScene) {
    ParameterSet params;
    SimulatedSource source(demoScene(), params, false);
    const auto frame = source.grabWithTruth();
    ASSERT_TRUE(frame);
    const auto s = TabletopSegmenter(params).segment(frame->frame);
    ASSERT_TRUE(s.planeFound) << s.status;
    for (const auto& object : frame->truth.objects) {
        double best = 0;
        for (const auto& c : s.clusters) {
            best =
                std::max(best, double((c.box & object.box).area()) / (c.box | object.box).area());
        }
        // Box growth brings back the flat handles of the cutlery.
        EXPECT_GT(best, 0.8) << object.name << " box " << object.box << " has no matching cluster";
    }
}

/// Sides of the demo scene's object outline boxes (over 3 frames) within 1 px of the true outline's
/// box, and their mean distance from it in pixels.
std::pair<double, double> boxSideAgreement(const ParameterSet& params) {
    SimulatedSource source(demoScene(), params, false);
    int sides = 0, close = 0;
    double distance = 0;
    for (int frame = 0; frame < 3; ++frame) {
        const auto f = source.grabWithTruth();
        const auto s = TabletopSegmenter(params).segment(f->frame);
        for (const auto& object : f->truth.objects) {
            for (const auto& c : s.clusters) {
                const cv::Rect& box = c.outlineBox;
                if ((box & object.box).area() < 0.8 * (box | object.box).area()) continue;
                for (const int d :
                     {box.x - object.box.x, box.y - object.box.y, box.br().x - object.box.br().x,
                      box.br().y - object.box.br().y}) {
                    ++sides;
                    close += std::abs(d) <= 1 ? 1 : 0;
                    distance += std::abs(d);
                }
            }
        }
    }
    return {double(close) / std::max(1, sides), distance / std::max(1, sides)};
}

TEST(TabletopSegmenter, ObjectBoxesFollowTheOutlineAtFullResolution) {
    ParameterSet params;
    const auto [closeShare, meanPx] = boxSideAgreement(params);
    EXPECT_GT(closeShare, 0.97);
    params.set(param::cloud_box_colour_px, 0);  // depth alone: the last rows at the table are lost
    const auto [depthCloseShare, depthMeanPx] = boxSideAgreement(params);
    EXPECT_LT(meanPx, 0.5 * depthMeanPx) << closeShare << " vs " << depthCloseShare;
    params.set(param::cloud_box_band_px, 0);  // the voxel clusters' boxes: a pixel or two inside
    const auto [voxelCloseShare, voxelMeanPx] = boxSideAgreement(params);
    EXPECT_LT(depthMeanPx, 0.6 * voxelMeanPx) << depthCloseShare << " vs " << voxelCloseShare;
}

const cv::Rect kBlock(300, 250, 40, 32);

/// A block 2 cm high in colour `bgr` whose front face slopes down to the table over its last ten
/// rows, so that the last two stand under cloud.box.min_height_m; the last row has no depth
/// (seen at a grazing angle).
Frame blockWithASlopedFront(const cv::Scalar& bgr) {
    Frame f = tableFrame();
    raise(f, {300, 250, 40, 22}, 0.02);
    for (int v = 272; v < 282; ++v) raise(f, {300, v, 40, 1}, 0.002 * (281 - v));
    f.color(kBlock).setTo(bgr);
    f.depth(cv::Rect(300, 281, 40, 1)).setTo(std::numeric_limits<float>::quiet_NaN());
    return f;
}

/// The outline box of the one object in `f`, or an empty box when there is not one.
cv::Rect outline(const Frame& f, const ParameterSet& params,
                 const std::optional<LaserLight>& laser = std::nullopt) {
    const auto s = TabletopSegmenter(params).segment(f, laser);
    return s.clusters.size() == 1u ? s.clusters[0].outlineBox : cv::Rect();
}

/// The outline of blockWithASlopedFront() whose shadow darkens the table below and right of it.
cv::Rect outlineOverAShadow(const cv::Scalar& bgr, const ParameterSet& params) {
    Frame f = blockWithASlopedFront(bgr);
    for (const cv::Rect shadow : {cv::Rect(296, 282, 46, 4), cv::Rect(340, 250, 2, 32)})
        f.color(shadow).setTo(cv::Scalar(63, 77, 98));  // the table's colour at 0.7 of its level
    return outline(f, params);
}

TEST(TabletopSegmenter, OutlineBoxesTakeTheLowestRowsByColourAndNotTheShadow) {
    ParameterSet params;
    for (const cv::Scalar& bgr : {cv::Scalar(40, 40, 200), cv::Scalar(20, 20, 20)}) {
        EXPECT_EQ(outlineOverAShadow(bgr, params), kBlock) << "colour " << bgr;
    }
    params.set(param::cloud_box_colour_px, 0);  // depth alone: the low rows are lost in the table
    EXPECT_EQ(outlineOverAShadow(cv::Scalar(40, 40, 200), params), cv::Rect(300, 250, 40, 30));
    // Without the shadow model the shadow is nearer in colour to the dark block than the table.
    params.set(param::cloud_box_colour_px, 2);
    params.set(param::cloud_box_shadow_brightness, 1.0);
    EXPECT_GT(outlineOverAShadow(cv::Scalar(20, 20, 20), params).br().x, kBlock.br().x);
}

TEST(TabletopSegmenter, OutlineBoxesDoNotGrowOverTheLaserDotBesideTheObject) {
    // An orange block with the red dot on its bottom edge, whose halo on the table below is
    // orange light, like the block's. Only the last row is left to the colour step.
    Frame f = blockWithASlopedFront(cv::Scalar(20, 110, 240));
    raise(f, {300, 280, 40, 1}, 0.004);
    f.color(cv::Rect(316, 282, 10, 1)).setTo(cv::Scalar(70, 120, 255));
    const cv::Rect2f dot(318, 277, 6, 6);
    const ParameterSet params;
    EXPECT_GT(outline(f, params).br().y, kBlock.br().y) << "the test needs a halo that misleads";
    EXPECT_EQ(outline(f, params, LaserLight{dot, 2}), kBlock);
    // Leaving out another channel than the red laser's does not help.
    EXPECT_GT(outline(f, params, LaserLight{dot, 1}).br().y, kBlock.br().y);
}

TEST(TabletopSegmenter, ObjectBoxesGrowOverFlatPartsNearTheTable) {
    // A fork: a head 2 cm high and a 3 mm thin handle, under the 5 mm object threshold.
    Frame f = tableFrame();
    const cv::Rect head(300, 260, 30, 20), handle(330, 265, 80, 10);
    raise(f, head, 0.02);
    raise(f, handle, 0.003);
    addNoise(f);
    ParameterSet params;
    const auto grown = TabletopSegmenter(params).segment(f);
    ASSERT_EQ(grown.clusters.size(), 1u) << grown.status;
    EXPECT_GT(coveredShare(grown.clusters[0].box, handle), 0.9) << grown.clusters[0].box;
    // No growth over the noisy table: the box stays within a few pixels of head and handle.
    const cv::Rect object = head | handle;
    EXPECT_LT(grown.clusters[0].box.area(), 1.3 * object.area()) << grown.clusters[0].box;

    params.set(param::cloud_object_grow_enabled, false);
    const auto plain = TabletopSegmenter(params).segment(f);
    ASSERT_EQ(plain.clusters.size(), 1u) << plain.status;
    EXPECT_LT(coveredShare(plain.clusters[0].box, handle), 0.5) << plain.clusters[0].box;
    // The handle's points join the cluster, and pull its centroid toward the handle.
    EXPECT_GT(grown.clusters[0].points, 2 * plain.clusters[0].points);
    const CameraIntrinsics& k = f.intrinsics;
    EXPECT_GT(k.project(grown.clusters[0].centroid.cast<double>()).x(),
              k.project(plain.clusters[0].centroid.cast<double>()).x() + 15.0);
}

TEST(TabletopSegmenter, GrowthNeverJoinsTwoObjectsThroughALowPartTheyShare) {
    // Two heads joined by one thin strip: the strip belongs to neither box.
    Frame f = tableFrame();
    const cv::Rect left(200, 260, 30, 20), right(400, 260, 30, 20), strip(230, 265, 170, 10);
    raise(f, left, 0.02);
    raise(f, right, 0.02);
    raise(f, strip, 0.003);
    addNoise(f);
    const auto s = TabletopSegmenter().segment(f);
    ASSERT_EQ(s.clusters.size(), 2u) << s.status;
    for (const auto& c : s.clusters) {
        EXPECT_LT(coveredShare(c.box, strip), 0.3) << c.box;
        EXPECT_TRUE(coveredShare(c.box, left) > 0.9 || coveredShare(c.box, right) > 0.9) << c.box;
    }
}

TEST(TabletopSegmenter, ARegionTooLargeForAnObjectIsIgnoredAndSaidSo) {
    Frame f = tableFrame();
    addBlock(f, {100, 250, 200, 150}, 0.05);
    addBlock(f, {400, 220, 30, 30}, 0.04);
    ParameterSet params;
    params.set(param::cloud_cluster_max_points, 500);  // the larger block exceeds it
    const auto s = TabletopSegmenter(params).segment(f);
    EXPECT_EQ(s.clusters.size(), 1u) << s.status;
    EXPECT_NE(s.status.find("1 region above the table too large for an object ignored"),
              std::string::npos)
        << s.status;
}

TEST(TabletopSegmenter, AHoleInTheDepthNarrowerThanTheToleranceDoesNotSplitAnObject) {
    // A block with a column of pixels without depth across it (a specular stripe): 4 mm at half
    // a metre, under the 15 mm cluster tolerance. The organized search looks across the hole in
    // 3D, as the voxel path's k-d tree does; joining only neighbouring pixels would part it.
    Frame f = tableFrame();
    raise(f, {300, 250, 40, 30}, 0.03);
    f.depth(cv::Rect(318, 250, 4, 30)).setTo(std::numeric_limits<float>::quiet_NaN());
    for (const char* method : {"organized", "voxel"}) {
        ParameterSet params;
        params.set(param::cloud_method, std::string(method));
        const auto s = TabletopSegmenter(params).segment(f);
        ASSERT_EQ(s.clusters.size(), 1u) << method << ": " << s.status;
        EXPECT_GT(coveredShare(s.clusters[0].box, {300, 250, 40, 30}), 0.9) << method;
    }
}

TEST(TabletopSegmenter, TheOrganizedSearchFindsTheVoxelPathsObjectsInTheDemoScene) {
    ParameterSet organized, voxel;
    voxel.set(param::cloud_method, std::string("voxel"));
    SimulatedSource source(demoScene(), organized, false);
    const auto frame = source.grabWithTruth();
    ASSERT_TRUE(frame);
    const auto a = TabletopSegmenter(organized).segment(frame->frame);
    const auto b = TabletopSegmenter(voxel).segment(frame->frame);
    ASSERT_EQ(a.clusters.size(), b.clusters.size()) << a.status << " vs " << b.status;
    EXPECT_NEAR(a.plane[3], b.plane[3], 0.003);
    EXPECT_GT(a.plane.head<3>().dot(b.plane.head<3>()), std::cos(1.0 * M_PI / 180.0));
    for (const auto& c : a.clusters) {
        double best = 0;
        for (const auto& d : b.clusters) {
            const double iou =
                double((c.outlineBox & d.outlineBox).area()) / (c.outlineBox | d.outlineBox).area();
            best = std::max(best, iou);
        }
        EXPECT_GT(best, 0.95) << c.outlineBox;
    }
}

TEST(TabletopSegmenter, KeepsTheLastFramesTableWhileItHoldsAndFollowsItsDrift) {
    Frame first = tableFrame();
    addBlock(first, {200, 250, 40, 50}, 0.05);
    addNoise(first);
    const TabletopSegmentation fit = TabletopSegmenter().segment(first);
    ASSERT_TRUE(fit.planeFound) << fit.status;
    EXPECT_FALSE(fit.planeTracked);
    // The next frame: the camera sank 4 mm, within the plane's inlier distance (8 mm).
    Frame next = tableFrame(kCameraHeight - 0.004);
    addBlock(next, {200, 250, 40, 50}, 0.05);
    addNoise(next);
    const TabletopSegmentation tracked = TabletopSegmenter().segment(next, std::nullopt, &fit);
    ASSERT_TRUE(tracked.planeFound) << tracked.status;
    EXPECT_TRUE(tracked.planeTracked);
    EXPECT_FALSE(tracked.objectsKept);  // 4 mm over the 3 mm of cloud.keep.max_change_m
    EXPECT_DOUBLE_EQ(tracked.planeFitInlierShare, fit.planeFitInlierShare);
    // Refined on the new frame's points, not the old plane: 4 mm nearer the camera.
    EXPECT_NEAR(tracked.plane[3], kCameraHeight - 0.004, 0.001);
    EXPECT_GT(tracked.plane.head<3>().dot(upAxis(kTilt).cast<float>()), 0.9999);
    EXPECT_EQ(tracked.clusters.size(), 1u) << tracked.status;
}

TEST(TabletopSegmenter, FitsTheTableAgainWhenTheLastOneNoLongerHolds) {
    const TabletopSegmentation before = TabletopSegmenter().segment(tableFrame());
    ASSERT_TRUE(before.planeFound);
    // The camera was lifted by 10 cm: the old plane holds none of the new table.
    const TabletopSegmentation after =
        TabletopSegmenter().segment(tableFrame(kCameraHeight + 0.1), std::nullopt, &before);
    ASSERT_TRUE(after.planeFound) << after.status;
    EXPECT_FALSE(after.planeTracked);
    EXPECT_NEAR(after.plane[3], kCameraHeight + 0.1, 0.002);

    // cloud.plane.track_inlier_loss 0: RANSAC on every frame, even on the same one.
    ParameterSet params;
    params.set(param::cloud_plane_track_inlier_loss, 0.0);
    params.set(param::cloud_keep_max_change_m, 0.0);
    const TabletopSegmentation refit =
        TabletopSegmenter(params).segment(tableFrame(), std::nullopt, &before);
    EXPECT_FALSE(refit.planeTracked);
    EXPECT_TRUE(refit.planeFound);
    // A previous frame without a plane gives no table to start from.
    const TabletopSegmentation none;
    EXPECT_FALSE(TabletopSegmenter().segment(tableFrame(), std::nullopt, &none).planeTracked);
}

TEST(TabletopSegmenter, KeepsTheObjectsWhileTheDepthHoldsStillAndFindsThemAgainWhenOneMoves) {
    const TabletopSegmenter segmenter;
    const TabletopSegmentation found = segmenter.segment(twoBlocks());
    ASSERT_EQ(found.clusters.size(), 2u) << found.status;
    EXPECT_FALSE(found.objectsKept);

    // The same scene with the sensor's fresh noise: the objects are kept, the boxes stay.
    const Frame again = twoBlocks(400, 8);
    const TabletopSegmentation kept = segmenter.segment(again, std::nullopt, &found);
    EXPECT_TRUE(kept.objectsKept);
    ASSERT_EQ(kept.clusters.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {
        EXPECT_EQ(kept.clusters[i].box, found.clusters[i].box);
        EXPECT_EQ(kept.clusters[i].outlineBox, found.clusters[i].outlineBox);
    }

    // The smaller block moved 60 px to the right: found again, where it is now.
    const Frame moved = twoBlocks(460);
    const TabletopSegmentation refound = segmenter.segment(moved, std::nullopt, &kept);
    EXPECT_FALSE(refound.objectsKept);
    EXPECT_TRUE(refound.planeTracked);
    ASSERT_EQ(refound.clusters.size(), 2u) << refound.status;
    EXPECT_TRUE(refound.clusters[1].box.contains({475, 235})) << refound.clusters[1].box;
    // The larger block, far from the move, is the earlier frame's cluster itself.
    EXPECT_EQ(refound.keptClusters, 1);
    EXPECT_EQ(refound.clusters[0].cloud, found.clusters[0].cloud);
    // What a search of the whole frame finds.
    const TabletopSegmentation whole = segmenter.segment(moved);
    ASSERT_EQ(whole.clusters.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {
        EXPECT_EQ(refound.clusters[i].points, whole.clusters[i].points);
        EXPECT_EQ(refound.clusters[i].box, whole.clusters[i].box);
    }
    // Each block is measured from the frame its objects were found in: the moved scene, seen
    // again with fresh noise, holds still everywhere.
    EXPECT_TRUE(segmenter.segment(twoBlocks(460, 9), std::nullopt, &refound).objectsKept);

    // cloud.keep.max_change_m 0: segmented on every frame.
    ParameterSet params;
    params.set(param::cloud_keep_max_change_m, 0.0);
    EXPECT_FALSE(TabletopSegmenter(params).segment(again, std::nullopt, &found).objectsKept);
}

TEST(TabletopSegmenter, AnObjectBesideAMoveIsFoundAgainAndACameraMoveKeepsNone) {
    const Frame first = twoBlocks();
    const TabletopSegmenter segmenter;
    const TabletopSegmentation found = segmenter.segment(first);
    ASSERT_EQ(found.clusters.size(), 2u) << found.status;

    // A hand comes in 10 px beside the larger block (within a block of its box): that block is
    // searched again with the hand, the one far away is kept.
    Frame hand = first;
    addBlock(hand, {250, 250, 20, 20}, 0.1);
    const TabletopSegmentation beside = segmenter.segment(hand, std::nullopt, &found);
    EXPECT_EQ(beside.keptClusters, 1);
    EXPECT_EQ(beside.clusters.size(), 3u) << beside.status;

    // The camera was lifted by 10 cm: the table is fit again and no cluster is kept.
    Frame lifted = tableFrame(kCameraHeight + 0.1);
    addBlock(lifted, {400, 220, 30, 30}, 0.04);
    const TabletopSegmentation refit = segmenter.segment(lifted, std::nullopt, &found);
    EXPECT_FALSE(refit.planeTracked);
    EXPECT_EQ(refit.keptClusters, 0);
    ASSERT_EQ(refit.clusters.size(), 1u) << refit.status;
    EXPECT_NE(refit.clusters[0].cloud, found.clusters[1].cloud);

    // The voxel path, the reference, searches the whole frame.
    ParameterSet voxel;
    voxel.set(param::cloud_method, std::string("voxel"));
    const TabletopSegmenter reference(voxel);
    EXPECT_EQ(reference.segment(hand, std::nullopt, &found).keptClusters, 0);
}
