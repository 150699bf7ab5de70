#pragma once

#include "arm/JacoKinematics.h"

#include <array>

namespace lasergrasp::core {

/// Closure of the three fingers of the j2n6s300, each in [0, 1]: 0 fully open, 1 fully closed
/// (the finger's proximal joint at its upper limit). Finger 0 is the thumb, which faces
/// fingers 1 and 2 across the palm.
struct FingerClosure {
    std::array<double, 3> value{};
};

/// What the arm is doing: its joints and its fingers.
struct ArmState {
    JacoJoints joints;
    FingerClosure fingers;
};

}  // namespace lasergrasp::core
