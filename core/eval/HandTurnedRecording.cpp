#include "eval/HandTurnedRecording.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>

#include <nlohmann/json.hpp>

#include "io/SourceError.h"
#include "io/TumRecorder.h"
#include "sim/SceneLoader.h"
#include "sim/SimulatedTurntable.h"

namespace lasergrasp::core {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kFps = 30.0;
constexpr int kHandInFrames = 5;   ///< the hand reaches the object before it turns it
constexpr int kHandOutFrames = 3;  ///< and stays a moment after

/// Appends the frames of a script as it is written: rests and hand turns.
class ScriptWriter {
public:
    explicit ScriptWriter(std::vector<HandTurnFrame>& frames) : frames_(frames) {}

    void rest(int frames) {
        for (int i = 0; i < frames; ++i) frames_.push_back({yaw_, std::nullopt});
    }

    /// The hand comes in, turns the object to `toRad` over `frames` frames (eased) and leaves.
    void turnTo(double toRad, int frames) {
        const double from = yaw_;
        for (int i = 0; i < kHandInFrames; ++i) frames_.push_back({from, 0.0});
        for (int i = 1; i <= frames; ++i) {
            const double t = double(i) / frames;
            yaw_ = from + (toRad - from) * t * t * (3.0 - 2.0 * t);
            frames_.push_back({yaw_, yaw_ - from});
        }
        for (int i = 0; i < kHandOutFrames; ++i) frames_.push_back({yaw_, toRad - from});
    }

private:
    std::vector<HandTurnFrame>& frames_;
    double yaw_ = 0.0;
};

/// Where a hand holds `object` (turntable frame, before its turn about the axis): its palm
/// against the object, half-way up.
Eigen::Translation3d handGrip(const Mesh& object) {
    double reach = 0.0;
    for (const auto& v : object.vertices) reach = std::max(reach, double(std::hypot(v.x(), v.y())));
    return Eigen::Translation3d(0.75 * reach + 0.02, 0.0,
                                std::max(0.5 * double(object.maxCorner().z()), 0.02));
}

}  // namespace

std::vector<HandTurnFrame> handTurnScript(int k, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> error(-4.0 * kDeg, 4.0 * kDeg);
    std::uniform_int_distribution<int> restFrames(20, 35);
    std::uniform_int_distribution<int> turnFrames(12, 22);
    std::uniform_int_distribution<int> style(0, 2);
    std::vector<HandTurnFrame> frames;
    ScriptWriter script(frames);
    script.rest(restFrames(rng));
    const double step = 2.0 * M_PI / k;
    double previous = 0.0;
    for (int i = 1; i < k; ++i) {
        const double target = i * step + error(rng);
        const int how = i == 1 ? 1 : i == 2 ? 2 : style(rng);
        if (how == 1) {  // half-way, a rest, then on
            script.turnTo(previous + 0.55 * (target - previous), turnFrames(rng));
            script.rest(restFrames(rng));
        } else if (how == 2) {  // too far, a rest, then back
            script.turnTo(target + 18.0 * kDeg, turnFrames(rng));
            script.rest(restFrames(rng));
        }
        script.turnTo(target, turnFrames(rng));
        script.rest(restFrames(rng));
        previous = target;
    }
    return frames;
}

std::string HandTurnedReport::toJson() const {
    nlohmann::json rests = nlohmann::json::array();
    for (const double yaw : restYawsRad) rests.push_back(yaw / kDeg);
    return nlohmann::json{
        {"folder", folder}, {"object", object}, {"frames", frames}, {"rest_turns_deg", rests}}
        .dump(2);
}

HandTurnedReport writeHandTurnedRecording(ObjectKind kind, int k, std::uint64_t seed,
                                          const std::filesystem::path& out,
                                          const ParameterSet& params) {
    const Scene scene = demoScene();
    const SceneObject& object = objectOfKind(scene, kind);
    SimulatedTurntable turntable(scene, object.id, params);
    // The hand comes from the camera's right and in front, so it hides part of the object.
    const Eigen::Matrix3d turntableFromCamera =
        turntable.cameraFromTurntable().linear().transpose();
    const Eigen::Vector3d frontRight = turntableFromCamera * Eigen::Vector3d(1.0, 0.0, -1.0);
    const double baseAngle = std::atan2(frontRight.y(), frontRight.x());
    const Eigen::Translation3d grip = handGrip(*object.mesh);
    const std::vector<HandTurnFrame> script = handTurnScript(k, seed);
    HandTurnedReport report;
    report.folder = out.string();
    report.object = kindName(kind);
    TumRecorder recorder(out);
    std::filesystem::create_directories(out / "truth");
    std::ofstream truth(out / "truth" / "turns.csv");
    truth << "frame,time_s,turn_deg,hand\n";
    for (std::size_t i = 0; i < script.size(); ++i) {
        const HandTurnFrame& f = script[i];
        std::optional<Eigen::Isometry3d> hand;
        if (f.handAngleRad)
            hand = Eigen::AngleAxisd(baseAngle + *f.handAngleRad, Eigen::Vector3d::UnitZ()) * grip;
        auto frame = std::make_shared<Frame>(turntable.frameWithHand(
            Eigen::Isometry3d(Eigen::AngleAxisd(f.yawRad, Eigen::Vector3d::UnitZ())), hand,
            int(i)));
        frame->timestampS = double(i) / kFps;
        recorder.addWaiting(frame);
        truth << i << ',' << frame->timestampS << ',' << f.yawRad / kDeg << ',' << (hand ? 1 : 0)
              << '\n';
        const bool restStarts = !f.handAngleRad && (i == 0 || script[i - 1].handAngleRad);
        if (restStarts) report.restYawsRad.push_back(f.yawRad);
    }
    const RecordingStats stats = recorder.finish();
    if (!stats.error.empty()) throw SourceError(out.string() + ": " + stats.error);
    if (stats.dropped > 0)
        throw SourceError(out.string() + ": the writer fell behind and dropped " +
                          std::to_string(stats.dropped) + " frames");
    if (!truth) throw SourceError((out / "truth" / "turns.csv").string() + ": cannot be written");
    report.frames = int(stats.frames);
    return report;
}

}  // namespace lasergrasp::core
