#pragma once

#include <Eigen/Geometry>

#include <memory>
#include <optional>
#include <vector>

#include "arm/ObstacleMap.h"
#include "cloud/TabletopSegmenter.h"

namespace lasergrasp::core {

/// The objects the camera sees on the table, but the one to grasp, as the arm's obstacles: an
/// ObstacleMap of the other clusters' points in the arm base frame. Built again only when the
/// clusters, the object to grasp or the options change (a kept segmentation keeps its map).
/// Worker thread only.
class ObservedObstacles {
public:
    /// The map for a frame's segmentation (null when there is none, or collisions are off);
    /// `target`, the index of the cluster to grasp (-1: none, every cluster is an obstacle);
    /// `armNow`, where the arm is (its own points are left out); `tableInBase`, the table plane.
    std::shared_ptr<const ObstacleMap> update(const TabletopSegmentation* segmentation, int target,
                                              const Eigen::Isometry3d& baseFromCamera,
                                              const ArmState& armNow,
                                              const std::optional<Eigen::Vector4d>& tableInBase);
    /// New options; the next update() builds the map again.
    void setOptions(const ObstacleMapOptions& options);

private:
    /// What the current map was built from.
    struct Source {
        std::vector<const void*> clouds;
        int target = -1;
        bool operator==(const Source& other) const {
            return clouds == other.clouds && target == other.target;
        }
    };

    ObstacleMapOptions options_;
    std::optional<Source> built_;
    std::shared_ptr<const ObstacleMap> map_;
};

}  // namespace lasergrasp::core
