#include "sim/SimulatedArmSetup.h"

#include "grasp/GraspOutcome.h"
#include "sim/SimulatedArm.h"
#include "sim/SimulatedGraspWorld.h"
#include "sim/SimulatedSource.h"

namespace lasergrasp::core {

ArmSetup simulatedArmSetup(SimulatedSource& source, const ParameterSet& params) {
    ArmSetup setup;
    setup.driver = std::make_shared<SimulatedArm>(simulatedArmOptionsFrom(params));
    setup.world = std::make_shared<SimulatedGraspWorld>(source, graspSuccessParamsFrom(params));
    setup.cameraFromArmBase = cameraFromArmBase(source.scene());
    return setup;
}

Eigen::Isometry3d cameraFromArmBase(const Scene& scene) {
    return scene.worldFromCamera.inverse() * scene.worldFromArmBase;
}

TableTop tableTopInCamera(const Scene& scene) {
    TableTop top;
    top.width = scene.table.width;
    top.depth = scene.table.depth;
    top.frame = scene.worldFromCamera.inverse();  // the table top is the world's z = 0, centred
    return top;
}

}  // namespace lasergrasp::core
