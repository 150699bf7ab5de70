#include "sim/SimulatedTurntable.h"

#include <stdexcept>

#include "common/SceneError.h"
#include "sim/ProceduralMeshes.h"
#include "sim/SeedHash.h"
#include "sim/SimulatedSource.h"

namespace lasergrasp::core {

SimulatedTurntable::SimulatedTurntable(const Scene& scene, int objectId, const ParameterSet& params)
    : scene_(scene), params_(params) {
    scene_.objects.clear();
    for (const auto& object : scene.objects) {
        if (object.id == objectId) scene_.objects.push_back(object);
    }
    if (scene_.objects.empty()) {
        throw SceneError("scene '" + scene.name + "' has no object " + std::to_string(objectId));
    }
    params_.set(param::sim_laser_enabled, false);
}

std::string SimulatedTurntable::name() const {
    return "simulation: " + object().name + " on the turntable";
}

Eigen::Isometry3d SimulatedTurntable::cameraFromTurntable() const {
    return scene_.worldFromCamera.inverse() * object().worldFromObject;
}

Frame SimulatedTurntable::frame(const Eigen::Isometry3d& motion, int take) {
    return frameWithHand(motion, std::nullopt, take);
}

Frame SimulatedTurntable::frameWithHand(const Eigen::Isometry3d& motion,
                                        const std::optional<Eigen::Isometry3d>& turntableFromHand,
                                        int take) {
    Scene moved = scene_;
    moved.objects.front().worldFromObject = object().worldFromObject * motion;
    if (turntableFromHand) {
        static const auto handMesh = std::make_shared<const Mesh>(makeHandMesh());
        SceneObject hand;
        hand.id = object().id + 1;
        hand.name = "hand";
        hand.meshSource = "procedural";
        hand.mesh = handMesh;
        hand.worldFromObject = object().worldFromObject * *turntableFromHand;
        hand.material = handMaterial();
        moved.objects.push_back(std::move(hand));
    }
    ParameterSet params = params_;
    params.set(param::sim_seed,
               int(mixSeed(std::uint64_t(params_.get(param::sim_seed)), std::uint64_t(take)) %
                   1000000000u));
    SimulatedSource source(std::move(moved), params, false);
    const auto frame = source.grab();
    if (!frame) throw std::runtime_error("the simulated camera gave no frame");
    return *frame;
}

RenderOutput SimulatedTurntable::idealRender(const Eigen::Isometry3d& motion) const {
    Scene moved = scene_;
    moved.objects.front().worldFromObject = object().worldFromObject * motion;
    return Rasterizer(CameraIntrinsics{}).render(moved);
}

}  // namespace lasergrasp::core
