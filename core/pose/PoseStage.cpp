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

}  // namespace

std::vector<std::shared_ptr<const TemplateLibrary>> loadTemplateLibraries(
    const std::string& dir, std::vector<std::string>& errors) {
    std::vector<std::shared_ptr<const TemplateLibrary>> libraries;
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) return libraries;
    std::vector<std::filesystem::path> folders;
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
        if (entry.is_directory() && std::filesystem::exists(entry.path() / "metadata.json"))
            folders.push_back(entry.path());
    }
    std::sort(folders.begin(), folders.end());
    for (const auto& folder : folders) {
        try {
            libraries.push_back(
                std::make_shared<const TemplateLibrary>(loadTemplateLibrary(folder.string())));
        } catch (const TemplateLibraryError& e) {
            errors.push_back(e.what());
        }
    }
    return libraries;
}

PoseStage::PoseStage(const ParameterSet& params) : params_(params) {}

void PoseStage::setParameters(const ParameterSet& params) {
    if (changedUnder("pose.model.", params, params_) ||
        changedUnder("pose.registration.", params, params_)) {
        models_.clear();  // rebuilt on the next estimate
    }
    params_ = params;
    reset();
}

void PoseStage::addLibrary(std::shared_ptr<const TemplateLibrary> library) {
    const auto same = std::find_if(libraries_.begin(), libraries_.end(),
                                   [&](const auto& l) { return l->name == library->name; });
    if (same != libraries_.end()) {
        *same = std::move(library);
    } else {
        libraries_.push_back(std::move(library));
    }
    models_.clear();
    reset();
}

std::shared_ptr<const PoseResult> PoseStage::update(
    const Eigen::Vector3f& centroid, const std::optional<Eigen::Vector4f>& tablePlane,
    const std::function<CloudXYZRGBConstPtr()>& targetCloud) {
    if (libraries_.empty()) return nullptr;
    if (last_ &&
        (centroid - lastCentroid_).norm() <= float(params_.get(param::pose_stage_reestimate_m))) {
        return last_;
    }
    const CloudXYZRGBConstPtr cloud = targetCloud();
    const CloudXYZRGB& target = *cloud;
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
    if (models_.size() != libraries_.size()) {
        models_.clear();
        for (const auto& l : libraries_) models_.push_back(buildLibraryModel(*l, params_));
    }
    result->estimate = estimatePose(library, target, method.value_or(PoseMethod::VfhModelIcp),
                                    params_, models_[best].get(), tablePlane);
    if (result->estimate.found) {
        auto moved = std::make_shared<CloudXYZRGB>();
        pcl::transformPointCloud(*library.views[std::size_t(result->estimate.templateIndex)].cloud,
                                 *moved, result->estimate.precise.transform);
        result->matchedTemplate = moved;
    }
    last_ = result;
    lastCentroid_ = centroid;
    return last_;
}

}  // namespace lasergrasp::core
