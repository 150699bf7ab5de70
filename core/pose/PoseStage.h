#pragma once

#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cloud/CloudTypes.h"
#include "params/ParameterTable.h"
#include "pose/PoseEstimator.h"
#include "pose/TemplateLibrary.h"

namespace lasergrasp::core {

/// The locked object's pose against the loaded libraries, for the cloud view and the grasp.
struct PoseResult {
    std::string library;  ///< the library whose templates matched best
    ObjectKind kind = ObjectKind::Cup;
    PoseEstimate estimate;
    /// Template X moved onto the target by the estimate (camera frame), for the overlay.
    CloudXYZRGBConstPtr matchedTemplate;
    /// The nearest VFH distance of every loaded library, in library order: why this one won.
    std::vector<std::pair<std::string, double>> libraryDistances;
};

/// Loads every library folder under `dir` (each subfolder but hidden ones). Libraries that fail
/// to load (a subfolder without metadata.json among them) are left out and their errors appended
/// to `errors`, and so is a `dir` that is not a folder. A missing `dir` is no error (nothing was
/// captured yet).
std::vector<std::shared_ptr<const TemplateLibrary>> loadTemplateLibraries(
    const std::string& dir, std::vector<std::string>& errors);

/// The pose stage of the pipeline. Which library: the one holding the template nearest to the
/// target's VFH (the object boxes from depth carry no kind). When: estimated once per locked
/// object; while the object's centroid stays within pose.stage.track_m the estimate is kept;
/// a move within pose.stage.reestimate_m is tracked (trackPose: a few ms), and estimated afresh
/// only when tracking loses more than pose.stage.track_inlier_loss of the inlier share or the
/// object moved further (another object, or a jump).
class PoseStage {
public:
    /// Reads pose.* from the parameters.
    explicit PoseStage(const ParameterSet& params = ParameterSet());

    /// New parameters; forgets the last estimate.
    void setParameters(const ParameterSet& params);
    /// Adds a library, replacing one of the same name; forgets the last estimate. Its model
    /// (buildLibraryModel, about a second) is built in the background, one library after
    /// another, so that loading never holds up the frames and the first lock finds it ready.
    void addLibrary(std::shared_ptr<const TemplateLibrary> library);
    /// Waits until every library's model is built.
    void waitForModels() const;
    /// The loaded libraries.
    const std::vector<std::shared_ptr<const TemplateLibrary>>& libraries() const {
        return libraries_;
    }

    /// The pose of the locked object at `centroid`, standing on `tablePlane` (the frame's table,
    /// camera frame; the library's capture-time table without it); null when no library is
    /// loaded. Reuses the last result while the object stays where it was; otherwise asks
    /// `targetCloud` for the object's points (gathering them at full resolution costs time, so
    /// only then) and tracks or estimates as above.
    std::shared_ptr<const PoseResult> update(
        const Eigen::Vector3f& centroid, const std::optional<Eigen::Vector4f>& tablePlane,
        const std::function<CloudXYZRGBConstPtr()>& targetCloud);
    /// Forgets the last estimate (the lock was lost).
    void reset() { last_.reset(); }

private:
    using ModelFuture = std::shared_future<std::shared_ptr<const LibraryModel>>;
    /// Starts building the model of library `index` once the one before it is built.
    void buildModel(std::size_t index);
    /// The model of library `index`, waiting for it if it is still being built.
    const LibraryModel& model(std::size_t index) const { return *models_[index].get(); }
    /// The last result tracked onto `target`; null when tracking fails or loses too much.
    std::shared_ptr<const PoseResult> tracked(
        const CloudXYZRGB& target, const Eigen::Vector3f& shift,
        const std::optional<Eigen::Vector4f>& tablePlane) const;
    /// A fresh estimate against the library nearest in VFH.
    std::shared_ptr<const PoseResult> estimated(
        const CloudXYZRGB& target, const std::optional<Eigen::Vector4f>& tablePlane) const;
    std::optional<std::size_t> libraryIndex(const std::string& name) const;

    ParameterSet params_;
    std::vector<std::shared_ptr<const TemplateLibrary>> libraries_;
    std::vector<ModelFuture> models_;  ///< buildLibraryModel(), per library
    std::shared_ptr<const PoseResult> last_;
    Eigen::Vector3f lastCentroid_ = Eigen::Vector3f::Zero();
    double estimatedConfidence_ = 0.0;  ///< of the last fresh estimate, which tracking keeps to
};

}  // namespace lasergrasp::core
