#include "eval/ArmBenchmark.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/Percentiles.h"
#include "sim/SeedHash.h"

namespace lasergrasp::core {

namespace {

double microsecondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
        .count();
}

}  // namespace

JacoJoints randomJointsWithinLimits(std::uint64_t seed, int index) {
    std::mt19937_64 rng(mixSeed(seed, std::uint64_t(index)));
    JacoJoints joints;
    for (std::size_t i = 0; i < joints.q.size(); ++i) {
        const JacoJointLimit& limit = jacoJointLimits()[i];
        std::uniform_real_distribution<double> range(limit.continuous ? -M_PI : limit.lowerRad,
                                                     limit.continuous ? M_PI : limit.upperRad);
        joints.q[i] = range(rng);
    }
    return joints;
}

std::string runArmBenchmark(int poses, std::uint64_t seed) {
    const JacoKinematics kinematics;
    std::vector<double> fkUs, ikUs;
    int reached = 0;
    double worstPositionM = 0.0, worstRotationRad = 0.0;
    for (int i = 0; i < poses; ++i) {
        const JacoJoints truth = randomJointsWithinLimits(seed, i);
        auto start = std::chrono::steady_clock::now();
        const Eigen::Isometry3d target = kinematics.forwardKinematics(truth);
        fkUs.push_back(microsecondsSince(start));
        start = std::chrono::steady_clock::now();
        const IkResult ik = kinematics.inverseKinematics(target, homePose());
        ikUs.push_back(microsecondsSince(start));
        if (!ik.ok) continue;
        ++reached;
        const Eigen::Isometry3d back = kinematics.forwardKinematics(ik.joints);
        worstPositionM =
            std::max(worstPositionM, (back.translation() - target.translation()).norm());
        worstRotationRad =
            std::max(worstRotationRad,
                     Eigen::AngleAxisd(back.linear().transpose() * target.linear()).angle());
    }
    const nlohmann::json report = {
        {"poses", poses},
        {"seed", seed},
        {"reached", poses > 0 ? double(reached) / poses : 0.0},
        {"round_trip_position_error_max_mm", worstPositionM * 1000.0},
        {"round_trip_rotation_error_max_deg", worstRotationRad * 180.0 / M_PI},
        {"fk_us_p50", percentile(fkUs, 50)},
        {"fk_us_p95", percentile(fkUs, 95)},
        {"ik_us_p50", percentile(ikUs, 50)},
        {"ik_us_p95", percentile(ikUs, 95)}};
    return report.dump(2);
}

}  // namespace lasergrasp::core
