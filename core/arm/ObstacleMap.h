#pragma once

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "arm/ArmState.h"

namespace lasergrasp::core {

class ParameterSet;

/// How observed points become obstacles and how close the arm may come to them
/// (arm.collision.*).
struct ObstacleMapOptions {
    bool enabled = true;
    double voxelM = 0.01;        ///< octree resolution
    double marginM = 0.01;       ///< the link proxies are grown by this for the test
    double selfPaddingM = 0.03;  ///< points this close to the arm as it is are the arm itself
    double tableBandM = 0.01;    ///< points this close above the table are the table
};

/// The options from the parameter table (arm.collision.*).
ObstacleMapOptions obstacleMapOptionsFrom(const ParameterSet& params);

/// What the camera saw that the arm must not touch, in the arm base frame: the occupied voxels
/// of an octree (octomap) built from observed points, tested against the arm's link proxies
/// (arm/ArmGeometry's capsules, grown by the margin) with FCL. Immutable once built, so one map
/// may be shared by the planner and the driver; queries are thread safe.
class ObstacleMap {
public:
    /// The map of `points` (base frame; non-finite ones are skipped), without the points within
    /// selfPaddingM of the arm's links in `armNow` (the camera sees the arm too: it is not an
    /// obstacle to itself) and, when `tableInBase` (n.p + d = 0, n up) is given, without those
    /// less than tableBandM above the table (the envelope checks the table as a plane).
    ObstacleMap(const std::vector<Eigen::Vector3d>& points, const ObstacleMapOptions& options,
                const std::optional<ArmState>& armNow,
                const std::optional<Eigen::Vector4d>& tableInBase);
    ~ObstacleMap();
    ObstacleMap(const ObstacleMap&) = delete;
    ObstacleMap& operator=(const ObstacleMap&) = delete;

    /// How many voxels are occupied (0: nothing to collide with).
    std::size_t occupiedVoxels() const { return occupied_; }
    /// How many of the given points were left out as the arm itself or the table.
    std::size_t pointsLeftOut() const { return leftOut_; }

    /// Why the arm in this state touches an observed obstacle ("the hand would touch an observed
    /// object at (0.42, 0.10, 0.03) m"), or empty when every link is clear of it.
    std::string problem(const ArmState& state) const;

private:
    struct Octree;
    std::unique_ptr<Octree> octree_;
    double marginM_;
    std::size_t occupied_ = 0;
    std::size_t leftOut_ = 0;
};

}  // namespace lasergrasp::core
