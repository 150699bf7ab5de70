#pragma once

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "cloud/CloudTypes.h"
#include "common/ObjectKind.h"

namespace lasergrasp::core {

/// PCL's Viewpoint Feature Histogram: 308 bins (pcl::VFHSignature308).
using VfhDescriptor = std::array<float, 308>;

/// One captured view of an object: the object turned by yawRad about the turntable axis.
struct TemplateView {
    int index = 0;              ///< 0 .. k-1; view 0 is the initial template
    double yawRad = 0.0;        ///< the turn from the initial template (view 0: 0) to this view
    CloudXYZRGBConstPtr cloud;  ///< the segmented object, camera frame, metres
    VfhDescriptor vfh{};        ///< of `cloud`, as the coarse match computes it
};

/// How a library was captured; stored so that a library says where it came from.
struct CaptureInfo {
    std::string source;       ///< "simulation: demo", "camera: ...": the frame source's name
    std::string createdUtc;   ///< ISO 8601, e.g. "2026-12-14T09:30:00Z"
    double voxelLeafM = 0.0;  ///< cloud.voxel_leaf_m used by the segmentation of the views
};

/// A sparse multi-view template library of one object (paper section 3.2).
///
/// Frames: every cloud is in the camera frame of the capture. cameraFromTurntable is the
/// turntable frame in camera coordinates: origin on the table at the axis the object turned
/// about, Z up along that axis. View i is the initial template turned by yawRad about it, so the
/// transform taking the initial template's points onto view i's is
/// cameraFromTurntable * Rz(yawRad) * cameraFromTurntable^-1 (viewFromInitial()).
struct TemplateLibrary {
    static constexpr int kSchemaVersion = 1;  ///< metadata.json "schema"; others are rejected

    std::string name;  ///< the folder name, e.g. "cup"
    ObjectKind kind = ObjectKind::Cup;
    int k = 0;  ///< number of views: equiangular on a turntable, as measured in a guided capture
    CaptureInfo capture;
    Eigen::Isometry3d cameraFromTurntable = Eigen::Isometry3d::Identity();
    std::vector<TemplateView> views;  ///< k views, index order
    /// The taught grasp: gripper pose in the turntable frame at the initial template.
    std::optional<Eigen::Isometry3d> turntableFromGrasp;

    /// The rigid transform (camera frame) taking the initial template onto view `index`.
    Eigen::Isometry3d viewFromInitial(int index) const;
};

/// Why a library could not be loaded or saved; what() names the file and the problem.
class TemplateLibraryError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Writes `library` to folder `dir` (created if missing): metadata.json (schema, name, class, k,
/// capture info, turntable frame, views with yaw, cloud file and VFH, the grasp when taught) and
/// one binary PCD per view, named by view and content (view_0_<64-bit digest>.pcd), so that a new
/// cloud never overwrites one the current metadata.json names. Every file is written to a
/// temporary name in `dir`, flushed and renamed into place, metadata.json last, so a crash leaves
/// the old or the new library, never a mixture; view files the new metadata does not name are
/// removed afterwards. An inconsistent library is refused before anything is written, and so is
/// a save into a folder another save is writing (FolderWriteLock), which changes nothing there.
/// Throws TemplateLibraryError.
void saveTemplateLibrary(const TemplateLibrary& library, const std::string& dir);

/// Reads and validates a library written by saveTemplateLibrary(). Throws TemplateLibraryError
/// with the file and the precise problem: a missing or unreadable file, bad JSON, a schema other
/// than kSchemaVersion, a missing or mistyped field, an unknown class, k not matching the views,
/// views not numbered 0..k-1, turns not increasing from 0 (view 0) to below 2*pi, a VFH of the
/// wrong length or not finite, a transform that is not rigid, a cloud named by a path outside
/// `dir`, an empty or unreadable PCD or one without x, y, z and rgb.
TemplateLibrary loadTemplateLibrary(const std::string& dir);

}  // namespace lasergrasp::core
