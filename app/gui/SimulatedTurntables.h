#pragma once

#include "sim/Scene.h"
#include "ui/TemplatePanel.h"

namespace lasergrasp::app {

/// The template panel's turntables in the simulation: for a locked result, the scene object on
/// whose axis the determined cluster stands, alone on the simulated turntable of `scene` (the
/// scene the source renders), as a caregiver would put the object the lock chose on it. A wrong
/// lock gives a wrong capture, as it would with a real camera. Results without a lock or a
/// determined cluster, and a cluster near no object of the scene, give no turntable and say why.
ui::TurntableFactory simulatedTurntables(core::Scene scene);

}  // namespace lasergrasp::app
