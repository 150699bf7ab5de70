#pragma once

#include <cstdint>
#include <string>

#include "arm/JacoKinematics.h"

namespace lasergrasp::core {

/// Joints drawn uniformly within the published limits (continuous joints over (-pi, pi]);
/// the same (seed, index) gives the same joints.
JacoJoints randomJointsWithinLimits(std::uint64_t seed, int index);

/// `lasergrasp-cli bench-arm`: for `poses` random joint vectors within the limits, FK, then IK
/// of that pose from the home seed, then FK again. JSON: poses, reached (share), the largest
/// position and rotation error of the round trip, and FK and IK microseconds per call (p50, p95).
std::string runArmBenchmark(int poses, std::uint64_t seed);

}  // namespace lasergrasp::core
