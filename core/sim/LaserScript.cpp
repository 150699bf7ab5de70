#include "sim/LaserScript.h"

#include <algorithm>
#include <numeric>
#include <optional>

#include <opencv2/core.hpp>

#include "sim/SeedHash.h"

namespace lasergrasp::core {

namespace {
constexpr std::uint64_t kOrderStream = 0x0DE5u;
constexpr std::uint64_t kOffStream = 0x0FFu;

/// 0..n-1, Fisher-Yates shuffled with the seed when there is one.
std::vector<int> shuffledOrder(int n, std::optional<std::uint64_t> seed) {
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    if (seed) {
        cv::RNG rng(*seed);
        for (int i = n - 1; i > 0; --i) std::swap(order[i], order[rng.uniform(0, i + 1)]);
    }
    return order;
}

}  // namespace

LaserScriptSettings LaserScriptSettings::fromParameters(const ParameterSet& params) {
    LaserScriptSettings s;
    s.sweepFrames = params.get(param::sim_laser_script_sweep_frames);
    s.dwellFrames = params.get(param::sim_laser_script_dwell_frames);
    s.offFrames = params.get(param::sim_laser_script_off_frames);
    return s;
}

LaserScript::LaserScript(const Scene& scene, LaserScriptSettings settings, std::uint64_t seed)
    : settings_(settings), seed_(seed) {
    settings_.sweepFrames = std::max(0, settings_.sweepFrames);
    settings_.dwellFrames = std::max(1, settings_.dwellFrames);
    settings_.offFrames = std::max(0, settings_.offFrames);
    for (const auto& object : scene.objects) {
        if (!object.mesh || object.mesh->vertices.empty()) continue;
        // The middle of the object's bounds: the beam toward it meets the side facing the user.
        const Eigen::Vector3f centre = 0.5f * (object.mesh->minCorner() + object.mesh->maxCorner());
        targets_.push_back({object.worldFromObject * centre.cast<double>(), object.id});
    }
    if (targets_.empty()) {
        const double x = scene.table.width / 4.0;
        const double y = scene.table.depth / 4.0;
        for (const auto& p : {Eigen::Vector2d(-x, -y), Eigen::Vector2d(x, -y),
                              Eigen::Vector2d(x, y), Eigen::Vector2d(-x, y)}) {
            targets_.push_back({Eigen::Vector3d(p.x(), p.y(), 0.0), 0});
        }
    }
}

std::uint64_t LaserScript::visitFrames() const {
    return std::uint64_t(settings_.sweepFrames + settings_.dwellFrames + settings_.offFrames);
}

std::vector<int> LaserScript::cycleOrder(std::uint64_t cycle) const {
    const int n = int(targets_.size());
    if (n <= 2) return shuffledOrder(n, std::nullopt);  // two targets simply alternate
    std::vector<int> order = shuffledOrder(n, mixSeed(seed_ ^ kOrderStream, cycle));
    // Never the same target twice in a row across a cycle boundary. The swap touches only the
    // first two places, so the previous cycle's last target is that of its plain shuffle.
    if (cycle > 0 &&
        order[0] == shuffledOrder(n, mixSeed(seed_ ^ kOrderStream, cycle - 1)).back()) {
        std::swap(order[0], order[1]);
    }
    return order;
}

const LaserScript::Target& LaserScript::targetOfVisit(std::uint64_t visit) const {
    const std::uint64_t n = targets_.size();
    return targets_[cycleOrder(visit / n)[visit % n]];
}

LaserAim LaserScript::aimAt(std::uint64_t frame) const {
    const std::uint64_t length = visitFrames();
    const std::uint64_t visit = frame / length;
    const int phase = int(frame % length);
    const Target& target = targetOfVisit(visit);
    LaserAim aim;
    aim.targetWorld = target.pointWorld;
    if (phase < settings_.sweepFrames) {
        const Eigen::Vector3d from =
            visit > 0 ? targetOfVisit(visit - 1).pointWorld : Eigen::Vector3d::Zero();
        const double s = double(phase + 1) / settings_.sweepFrames;
        const double eased = s * s * (3.0 - 2.0 * s);  // a hand accelerates and slows down
        aim.targetWorld = from + eased * (target.pointWorld - from);
        return aim;
    }
    aim.intendedObjectId = target.objectId;
    if (phase >= settings_.sweepFrames + settings_.dwellFrames &&
        mixSeed(seed_ ^ kOffStream, visit) % 3 == 0) {
        aim.on = false;
    }
    return aim;
}

}  // namespace lasergrasp::core
