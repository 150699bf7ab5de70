#include "pose/PoseStage.h"

#include <algorithm>
#include <filesystem>
#include <limits>

#include <pcl/common/transforms.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace lasergrasp::core {

namespace {

std::vector<VfhDescriptor> descriptorsOf(const TemplateLibrary& library) {
    std::vector<VfhDescriptor> descriptors;
    for (const auto& view : library.views) descriptors.push_back(view.vfh);
    return descriptors;
}

/// Template X moved onto the target by the estimate (camera frame); null when none was found.
CloudXYZRGBConstPtr movedTemplate(const TemplateLibrary& library, const PoseEstimate& e) {
    if (!e.found) return nullptr;
    auto moved = std::make_shared<CloudXYZRGB>();
    pcl::transformPointCloud(*library.views[std::size_t(e.templateIndex)].cloud, *moved,
                             e.precise.transform);
    return moved;
}

/// The library folders of `dir`: every subfolder but hidden ones (a file manager's or a version
/// control's, never a library), sorted; entries that cannot be read are said in `errors`.
std::vector<std::filesystem::path> libraryFolders(const std::string& dir,
                                                  std::vector<std::string>& errors) {
    std::vector<std::filesystem::path> folders;
    // Every call with an error code: one entry that cannot be read (a symlink loop, a folder
    // without permission) is reported and the others still load.
    const auto unreadable = [&](const std::filesystem::path& path, const std::error_code& why) {
        errors.push_back(path.string() + ": cannot be read (" + why.message() + ")");
    };
    std::error_code ec;
    for (std::filesystem::directory_iterator it(dir, ec), end; it != end; it.increment(ec)) {
        if (ec) break;
        std::error_code entryError;
        if (it->path().filename().string().front() == '.') continue;
        if (it->is_directory(entryError)) {
            folders.push_back(it->path());
        } else if (entryError) {
            unreadable(it->path(), entryError);
        }
    }
    if (ec) unreadable(dir, ec);
    std::sort(folders.begin(), folders.end());
    return folders;
}

}  // namespace

std::vector<std::shared_ptr<const TemplateLibrary>> loadTemplateLibraries(
    const std::string& dir, std::vector<std::string>& errors) {
    std::vector<std::shared_ptr<const TemplateLibrary>> libraries;
    std::error_code ec;
    const std::filesystem::file_status status = std::filesystem::status(dir, ec);
    if (status.type() == std::filesystem::file_type::not_found) return libraries;
    if (!std::filesystem::is_directory(status)) {
        // Set by hand (pose.library_dir) to a file, or unreadable: the user expects libraries.
        errors.push_back(dir + ": " +
                         (ec ? "cannot be read (" + ec.message() + ")"
                             : std::string("not a folder of template libraries")));
        return libraries;
    }
    // A subfolder without metadata.json is said too (loadTemplateLibrary names the file): an
    // object whose library is left out is one the lock cannot name.
    for (const auto& folder : libraryFolders(dir, errors)) {
        try {
            libraries.push_back(
                std::make_shared<const TemplateLibrary>(loadTemplateLibrary(folder.string())));
        } catch (const std::exception& e) {  // TemplateLibraryError, or a file system's error
            errors.push_back(e.what());
        }
    }
    return libraries;
}

PoseStage::PoseStage(const ParameterSet& params) : params_(params) {}

void PoseStage::setParameters(const ParameterSet& params) {
    const bool rebuild = changedUnder("pose.model.", params, params_) ||
                         changedUnder("pose.registration.", params, params_);
    params_ = params;
    if (rebuild) {
        for (std::size_t i = 0; i < libraries_.size(); ++i) buildModel(i);
    }
    reset();
}

void PoseStage::addLibrary(std::shared_ptr<const TemplateLibrary> library) {
    const auto same = std::find_if(libraries_.begin(), libraries_.end(),
                                   [&](const auto& l) { return l->name == library->name; });
    const auto index = std::size_t(same - libraries_.begin());
    if (same != libraries_.end()) {
        *same = std::move(library);
    } else {
        libraries_.push_back(std::move(library));
        models_.emplace_back();
    }
    buildModel(index);
    reset();
}

void PoseStage::waitForModels() const {
    for (const ModelFuture& m : models_) m.wait();
}

void PoseStage::buildModel(std::size_t index) {
    // One library after another: a single background thread at a time beside the frames.
    ModelFuture before = index > 0 ? models_[index - 1] : ModelFuture();
    models_[index] =
        std::async(std::launch::async, [library = libraries_[index], params = params_, before] {
            if (before.valid()) before.wait();
            return buildLibraryModel(*library, params);
        }).share();
}

std::shared_ptr<const PoseResult> PoseStage::update(
    const Eigen::Vector3f& centroid, const std::optional<Eigen::Vector4f>& tablePlane,
    const std::function<CloudXYZRGBConstPtr()>& targetCloud) {
    if (libraries_.empty()) return nullptr;
    const float moved = last_ ? (centroid - lastCentroid_).norm() : 0.0f;
    if (last_ && moved <= float(params_.get(param::pose_stage_track_m))) return last_;
    const CloudXYZRGBConstPtr cloud = targetCloud();
    std::shared_ptr<const PoseResult> result;
    if (last_ && moved <= float(params_.get(param::pose_stage_reestimate_m)))
        result = tracked(*cloud, centroid - lastCentroid_, tablePlane);
    if (!result) {
        result = estimated(*cloud, tablePlane);
        estimatedConfidence_ = result->estimate.confidence;
    }
    last_ = result;
    lastCentroid_ = centroid;
    return last_;
}

std::shared_ptr<const PoseResult> PoseStage::tracked(
    const CloudXYZRGB& target, const Eigen::Vector3f& shift,
    const std::optional<Eigen::Vector4f>& tablePlane) const {
    const auto index = libraryIndex(last_->library);
    if (!index || !last_->estimate.found) return nullptr;
    PoseEstimate e = trackPose(*libraries_[*index], target, last_->estimate, shift, params_,
                               model(*index), tablePlane);
    // Against the fresh estimate, so that a drift a little per frame adds up.
    const double loss = estimatedConfidence_ - e.confidence;
    if (!e.found || loss > params_.get(param::pose_stage_track_inlier_loss)) return nullptr;
    auto result = std::make_shared<PoseResult>(*last_);
    result->estimate = std::move(e);
    result->matchedTemplate = movedTemplate(*libraries_[*index], result->estimate);
    return result;
}

std::shared_ptr<const PoseResult> PoseStage::estimated(
    const CloudXYZRGB& target, const std::optional<Eigen::Vector4f>& tablePlane) const {
    auto result = std::make_shared<PoseResult>();
    const VfhDescriptor vfh = computeVfh(target, VfhSettings::fromParameters(params_));
    std::size_t best = 0;
    double bestDistance = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < libraries_.size(); ++i) {
        const CoarseMatchResult match = matchVfh(vfh, descriptorsOf(*libraries_[i]));
        const double distance =
            match.best >= 0 ? match.bestDistance : std::numeric_limits<double>::infinity();
        result->libraryDistances.emplace_back(libraries_[i]->name, distance);
        if (distance < bestDistance) {
            best = i;
            bestDistance = distance;
        }
    }
    const TemplateLibrary& library = *libraries_[best];
    result->library = library.name;
    result->kind = library.kind;
    const auto method = poseMethodFromName(params_.get(param::pose_method));
    result->estimate = estimatePose(library, target, method.value_or(PoseMethod::VfhModelIcp),
                                    params_, &model(best), tablePlane);
    result->matchedTemplate = movedTemplate(library, result->estimate);
    return result;
}

std::optional<std::size_t> PoseStage::libraryIndex(const std::string& name) const {
    for (std::size_t i = 0; i < libraries_.size(); ++i) {
        if (libraries_[i]->name == name) return i;
    }
    return std::nullopt;
}

}  // namespace lasergrasp::core
