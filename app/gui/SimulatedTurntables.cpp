#include "SimulatedTurntables.h"

#include <limits>

#include "common/SceneError.h"
#include "sim/SimulatedTurntable.h"

namespace lasergrasp::app {

namespace {

/// The scene object whose turntable axis (its own Z through its origin) passes nearest the
/// camera-frame point, within `maxDistanceM`: the object a caregiver would put on the turntable
/// for that cluster. Null when none is that near.
const core::SceneObject* objectOnAxisOf(const core::Scene& scene,
                                        const Eigen::Vector3d& pointInCamera, double maxDistanceM) {
    const Eigen::Vector3d point = scene.worldFromCamera * pointInCamera;
    const core::SceneObject* best = nullptr;
    double bestDistance = maxDistanceM;
    for (const auto& object : scene.objects) {
        const Eigen::Vector3d origin = object.worldFromObject.translation();
        const Eigen::Vector3d axis = object.worldFromObject.linear().col(2);
        const Eigen::Vector3d offset = point - origin;
        const double distance = (offset - offset.dot(axis) * axis).norm();
        if (distance <= bestDistance) {
            best = &object;
            bestDistance = distance;
        }
    }
    return best;
}

}  // namespace

ui::TurntableFactory simulatedTurntables(core::Scene scene) {
    return [scene = std::move(scene)](const core::FrameResult& result,
                                      const core::ParameterSet& params) {
        ui::CaptureSetup setup;
        if (!result.lock.locked || !result.lock.target) {
            setup.unavailable = ui::TemplatePanel::kNeedsLock;
            return setup;
        }
        if (!result.segmentation || !result.determination.found()) {
            setup.unavailable =
                "The locked object has no cloud to capture: " + result.determination.status;
            return setup;
        }
        const auto& cluster =
            result.segmentation->clusters[std::size_t(result.determination.cluster)];
        const double maxDistance = params.get(core::param::pose_capture_max_axis_distance_m);
        const core::SceneObject* object =
            objectOnAxisOf(scene, cluster.centroid.cast<double>(), maxDistance);
        if (object == nullptr) {
            setup.unavailable =
                "No object of the scene stands where the locked cluster is: "
                "aim the laser at the object's body";
            return setup;
        }
        try {
            setup.turntable = std::make_shared<core::SimulatedTurntable>(scene, object->id, params);
        } catch (const core::SceneError& e) {
            setup.unavailable = std::string("No turntable for this object: ") + e.what();
            return setup;
        }
        // The lock's kind when the detector knows it; otherwise the caregiver names what they put
        // on the turntable (the simulated caregiver knows the scene).
        setup.kind = result.lock.target->kind.value_or(object->kind);
        setup.name = core::kindName(setup.kind);
        return setup;
    };
}

}  // namespace lasergrasp::app
