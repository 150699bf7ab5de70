#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "cloud/CloudTypes.h"
#include "common/StageTiming.h"
#include "params/ParameterTable.h"
#include "sensor/Frame.h"

namespace lasergrasp::core {

/// One object candidate on the table: a Euclidean cluster of points above the table plane.
struct ObjectCluster {
    Eigen::Vector3f centroid = Eigen::Vector3f::Zero();  ///< camera frame, metres
    cv::Rect box;         ///< the cluster's points projected into the image (pixels)
    cv::Rect outlineBox;  ///< the object's outline at full resolution (fullResolutionBox())
    int points = 0;
    CloudXYZRGBConstPtr cloud;  ///< the cluster's points (camera frame)
};

/// A depth image in 16 px blocks, which tell where a scene moved between frames (cloud.keep.*).
struct DepthBlocks {
    cv::Mat meanDepth;   ///< CV_32F, the mean of each block's valid depths (metres)
    cv::Mat validShare;  ///< CV_32F, the share of each block's pixels with a valid depth
};

/// The table plane and the objects standing on it, or why there are none.
struct TabletopSegmentation {
    bool planeFound = false;
    Eigen::Vector4f plane =
        Eigen::Vector4f::Zero();  ///< ax + by + cz + d = 0, normal to the camera
    /// The plane is the previous frame's, refined on this frame's points, not fit again.
    bool planeTracked = false;
    double planeFitInlierShare = 0.0;  ///< the share of points the plane held when RANSAC fit it
    /// The clusters are an earlier frame's: the depth has held still since (cloud.keep.*).
    bool objectsKept = false;
    /// How many of the clusters are an earlier frame's: all with objectsKept, else those away
    /// from every block that moved.
    int keptClusters = 0;
    DepthBlocks objectsDepth;             ///< the depth each block's clusters were found in
    std::vector<ObjectCluster> clusters;  ///< largest first
    /// The cloud after the pass-through: voxel sampled ("voxel"), or every cloud.stride-th pixel
    /// ("organized"); the table is fit to it (to every second point of it: "organized"). With
    /// objectsKept, the cloud of the frame they were found in, so that both show one frame.
    CloudXYZRGBConstPtr filtered;
    std::vector<StageTiming> timings;
    std::string status;  ///< "3 objects", "no valid depth", "no table plane found", ...
};

/// The laser dot found in a frame: its box and the colour channel (0 = B, 1 = G, 2 = R) its
/// light lifts most, as vision's laserChannel() gives it.
struct LaserLight {
    cv::Rect2f box;
    int channel = 2;
};

/// The paper's cloud stage (section 3.1) with PCL, in this order, chosen for speed:
/// 1. depth to an organized cloud at cloud.stride (every 2nd pixel: a quarter of the points);
/// 2. pass-through on z, x, y; 3. with cloud.method "voxel", a voxel grid (5 mm): RANSAC and the
/// k-d tree below then see about 30k points instead of 300k; with "organized" (the default, two
/// to three times as fast), the cloud stays the camera's grid, RANSAC sees every second row and
/// column of it and the clusters below are searched among the grid's neighbours, then voxel
/// sampled; 4. RANSAC table plane (or the previous frame's, refined, while it holds); 5. points
/// above it; 6. Euclidean clusters; 7. concave split (LCCP) of clusters too large for one object;
/// 8. statistical outlier removal on each cluster only (cheaper than on the whole cloud, and
/// it is the clusters that matter); 9. the flat low parts each cluster's height threshold cut
/// off (fork handles), found in the image by hysteresis and joined to their cluster; with
/// "organized", the regions they grow into are found on the second core while step 6 runs.
class TabletopSegmenter {
public:
    /// Reads cloud.* from the parameter set.
    explicit TabletopSegmenter(const ParameterSet& params = ParameterSet());

    /// Segments one frame's depth; never throws for bad depth (the status says what is wrong).
    /// `laser`, the laser dot found in the frame, if any: its light is neither an object's
    /// colour nor the table's, so near it the outline boxes' colour step leaves out the laser's
    /// channel.
    /// `previous`, the segmentation of the camera's previous frame, where this one starts:
    /// - while no 16 px block of the depth has moved by more than cloud.keep.max_change_m since
    ///   its clusters were found, they are kept, and only their outline boxes (which follow the
    ///   laser) are found again;
    /// - else, with cloud.method "organized" and a tracked table, the clusters more than a block
    ///   away from every block that moved are kept, and the clusters are searched again only
    ///   among the points outside their boxes;
    /// - else, while its table still holds nearly as many points as when it was fit
    ///   (cloud.plane.track_inlier_loss), the table is refined by least squares on its inliers
    ///   instead of fit again by RANSAC.
    TabletopSegmentation segment(const Frame& frame,
                                 const std::optional<LaserLight>& laser = std::nullopt,
                                 const TabletopSegmentation* previous = nullptr) const;

private:
    ParameterSet params_;
};

}  // namespace lasergrasp::core
