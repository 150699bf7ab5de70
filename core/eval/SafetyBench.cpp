#include "eval/SafetyBench.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "arm/SafetyEnvelope.h"
#include "common/Percentiles.h"
#include "eval/ArmBenchmark.h"
#include "runtime/Pipeline.h"
#include "runtime/Worker.h"
#include "sim/SeedHash.h"
#include "sim/SimulatedArm.h"

namespace lasergrasp::core {

namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

std::int64_t nowNs() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
        .count();
}

double msBetween(std::int64_t earlierNs, std::int64_t laterNs) {
    return double(laterNs - earlierNs) * 1e-6;
}

/// Waits until `done` holds, for at most `timeout`; whether it held.
bool waitFor(const std::function<bool()>& done, Clock::duration timeout) {
    const auto deadline = Clock::now() + timeout;
    while (!done()) {
        if (Clock::now() > deadline) return false;
        std::this_thread::sleep_for(200us);
    }
    return true;
}

/// Small grey frames at 30 Hz in real time, or none while `silent` (a camera unplugged): the
/// bench is about the safety path, not about what the camera shows.
class TickSource final : public FrameSource {
public:
    std::string name() const override { return "safety-bench ticks"; }
    std::optional<Frame> grab() override {
        // Silence is looked at after the frame period, so that no frame in flight when the
        // camera goes silent is delivered after it.
        std::this_thread::sleep_for(33ms);
        while (silent && !interrupted_) std::this_thread::sleep_for(1ms);
        if (interrupted_) return std::nullopt;
        Frame frame;
        frame.intrinsics = CameraIntrinsics::nominal(160, 120);
        frame.color = cv::Mat(120, 160, CV_8UC3, cv::Scalar(90, 90, 90));
        frame.timestampS = std::chrono::duration<double>(Clock::now() - start_).count();
        frame.sequence = sequence_++;
        lastDeliveredNs = nowNs();
        return frame;
    }
    SourceInfo info() const override {
        SourceInfo info;
        info.name = name();
        info.hasDepth = false;
        info.rateHz = 30.0;
        return info;
    }
    void interrupt() override { interrupted_ = true; }

    std::atomic<bool> silent{false};
    std::atomic<std::int64_t> lastDeliveredNs{0};

private:
    std::atomic<bool> interrupted_{false};
    Clock::time_point start_ = Clock::now();
    std::uint64_t sequence_ = 0;
};

/// The pipeline with a stage that can be made long: what the worker is busy with while the
/// E-stop is pressed or the frame-age watchdog looks.
class LongStageProcessor final : public FrameProcessor {
public:
    LongStageProcessor(std::unique_ptr<Pipeline> pipeline, double longStageS)
        : pipeline_(std::move(pipeline)), longStage_(std::chrono::duration<double>(longStageS)) {}

    FrameResult process(const FramePtr& frame) override {
        FrameResult result = pipeline_->process(frame);
        if (makeLong) {
            inLongStage = true;
            std::this_thread::sleep_for(longStage_);
            inLongStage = false;
        }
        lastFinishedNs = nowNs();
        return result;
    }
    void jogArm(const JogCommand& command) override { pipeline_->jogArm(command); }
    void emergencyStop(StopCause cause) override { pipeline_->emergencyStop(cause); }
    bool armMoving() const override { return pipeline_->armMoving(); }

    std::atomic<bool> makeLong{false};
    std::atomic<bool> inLongStage{false};
    std::atomic<std::int64_t> lastFinishedNs{0};

private:
    std::unique_ptr<Pipeline> pipeline_;
    std::chrono::duration<double> longStage_;
};

/// The real worker, pipeline and simulated arm, and the bench's hands on them.
class Rig {
public:
    explicit Rig(const SafetyBenchOptions& options) : options_(options) {
        arm_ = std::make_shared<SimulatedArm>(simulatedArmOptionsFrom(options.params));
        auto source = std::make_unique<TickSource>();
        source_ = source.get();
        auto processor = std::make_unique<LongStageProcessor>(
            std::make_unique<Pipeline>(options.params, ArmSetup{arm_, nullptr, std::nullopt}),
            options.longStageS);
        processor_ = processor.get();
        Worker::Callbacks callbacks;
        callbacks.onMessage = [this](MessageLevel, const std::string& text) {
            if (text.rfind("arm halted:", 0) == 0) haltedAtNs_ = nowNs();
        };
        worker_ = std::make_unique<Worker>(std::move(source), std::move(processor), callbacks);
        worker_->start();
    }
    ~Rig() { worker_->stop(); }

    void watchdog(bool on) {
        WatchdogOptions o = watchdogOptionsFrom(options_.params);
        o.enabled = on;
        worker_->setWatchdog(o);
    }

    /// A 5 cm jog along x, alternating in direction so that the hand stays near home; waits
    /// until the arm moves. The jog clears the last stop's latched fault.
    void jog() {
        const double direction = (jogs_++ % 2 == 0) ? 1.0 : -1.0;
        worker_->post({"jog", [direction](FrameProcessor& p) {
                           JogCommand command;
                           command.translationM = Eigen::Vector3d(0.05 * direction, 0, 0);
                           p.jogArm(command);
                       }});
        if (!waitFor([&] { return processor_->armMoving(); }, 3s)) {
            throw std::runtime_error("safety-bench: the arm did not start moving on a jog");
        }
    }

    /// Waits for the arm to take the last stop (a frame after it) so that the watchdog re-arms.
    void settle() {
        waitFor([&] { return !processor_->armMoving() && !processor_->inLongStage; }, 5s);
    }

    /// The time of the next watchdog halt after `since`, or throws after 3 s.
    std::int64_t haltAfter(std::int64_t since) {
        if (!waitFor([&] { return haltedAtNs_ > since; }, 3s)) {
            throw std::runtime_error("safety-bench: no watchdog halted the arm within 3 s");
        }
        return haltedAtNs_;
    }

    SafetyBenchOptions options_;
    std::shared_ptr<SimulatedArm> arm_;
    TickSource* source_ = nullptr;
    LongStageProcessor* processor_ = nullptr;
    std::unique_ptr<Worker> worker_;
    std::atomic<std::int64_t> haltedAtNs_{0};
    int jogs_ = 0;
};

/// E-stops at a random moment of a long stage: from the call to the driver's halted state.
std::vector<double> estopLatencies(Rig& rig, int tries, std::uint64_t seed) {
    std::mt19937_64 rng(mixSeed(seed, 1));
    std::uniform_real_distribution<double> into(0.0, 0.5 * rig.options_.longStageS);
    std::vector<double> ms;
    rig.watchdog(false);  // the long stage would trip the frame-age watchdog first
    for (int t = 0; t < tries; ++t) {
        rig.jog();
        rig.processor_->makeLong = true;
        waitFor([&] { return rig.processor_->inLongStage.load(); }, 3s);
        std::this_thread::sleep_for(std::chrono::duration<double>(into(rng)));
        const std::int64_t pressed = nowNs();
        rig.worker_->emergencyStop();
        // isMoving() after a stop reads only the stop's atomic flag: safe from this thread
        // while the owner sleeps in its long stage.
        waitFor([&] { return !rig.arm_->isMoving(); }, 3s);
        ms.push_back(msBetween(pressed, nowNs()));
        rig.processor_->makeLong = false;
        rig.settle();
    }
    return ms;
}

/// Each wall-clock watchdog tripped `tries` times: ms from its signal's silence to the halt.
std::map<std::string, std::vector<double>> watchdogHalts(Rig& rig, int tries) {
    std::map<std::string, std::vector<double>> ms;
    rig.watchdog(true);
    for (int t = 0; t < tries; ++t) {
        rig.jog();
        rig.source_->silent = true;
        const std::int64_t lastFrame = rig.source_->lastDeliveredNs;
        ms["camera"].push_back(msBetween(lastFrame, rig.haltAfter(lastFrame)));
        rig.source_->silent = false;
        rig.settle();
    }
    for (int t = 0; t < tries; ++t) {
        rig.jog();
        rig.processor_->makeLong = true;
        waitFor([&] { return rig.processor_->inLongStage.load(); }, 3s);
        const std::int64_t lastFinished = rig.processor_->lastFinishedNs;
        ms["frame_age"].push_back(msBetween(lastFinished, rig.haltAfter(lastFinished)));
        rig.processor_->makeLong = false;
        rig.settle();
    }
    std::atomic<bool> beating{true}, quit{false};
    std::atomic<std::int64_t> lastBeatNs{0};
    std::thread screen([&] {
        while (!quit) {
            if (beating) {
                rig.worker_->screenAnswered();
                lastBeatNs = nowNs();
            }
            std::this_thread::sleep_for(100ms);
        }
    });
    std::this_thread::sleep_for(150ms);
    for (int t = 0; t < tries; ++t) {
        rig.jog();
        beating = false;
        const std::int64_t lastBeat = lastBeatNs;
        ms["screen"].push_back(msBetween(lastBeat, rig.haltAfter(lastBeat)));
        beating = true;
        std::this_thread::sleep_for(150ms);
        rig.settle();
    }
    quit = true;
    screen.join();
    return ms;
}

/// A random command for the session: a jog step, a pose anywhere around the arm (into the
/// user's box and under the table too), joints anywhere within the limits, or fingers.
ArmCommandResult randomCommand(SimulatedArm& arm, std::mt19937_64& rng, int index,
                               std::uint64_t seed) {
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::uniform_int_distribution<int> kind(0, 3);
    const Eigen::Isometry3d hand = arm.kinematics().forwardKinematics(arm.state().joints);
    switch (kind(rng)) {
        case 0: {
            Eigen::Isometry3d target = hand;
            target.translation() += 0.15 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
            return arm.moveLinear(target, 0.05 + 0.1 * std::abs(unit(rng)));
        }
        case 1: {
            Eigen::Isometry3d target = hand;
            target.translation() =
                Eigen::Vector3d(0.3 * unit(rng), 0.6 * unit(rng), 0.35 + 0.45 * unit(rng));
            return arm.moveToPose(target, 0.3 + 0.7 * std::abs(unit(rng)));
        }
        case 2:
            return arm.moveToJoints(randomJointsWithinLimits(seed, index),
                                    0.3 + 0.7 * std::abs(unit(rng)));
        default: {
            FingerClosure fingers;
            for (double& c : fingers.value) c = std::abs(unit(rng));
            return arm.setFingers(fingers);
        }
    }
}

/// Points of `count` random blocks (4-10 cm) standing on the table in front of the arm: the
/// objects a camera would see.
std::vector<Eigen::Vector3d> blocksOnTheTable(std::mt19937_64& rng, int count) {
    std::uniform_real_distribution<double> x(0.25, 0.75), y(-0.6, 0.6), size(0.04, 0.10);
    std::vector<Eigen::Vector3d> points;
    for (int b = 0; b < count; ++b) {
        const Eigen::Vector3d half(size(rng) / 2, size(rng) / 2, size(rng) / 2);
        const Eigen::Vector3d centre(x(rng), y(rng), half.z());
        for (double i = -half.x(); i <= half.x(); i += 0.005) {
            for (double j = -half.y(); j <= half.y(); j += 0.005) {
                for (double k = -half.z(); k <= half.z(); k += 0.005) {
                    points.push_back(centre + Eigen::Vector3d(i, j, k));
                }
            }
        }
    }
    return points;
}

/// The largest joint acceleration, in rad/s^2, between three joint states dt apart.
double jointAcceleration(const JacoJoints& a, const JacoJoints& b, const JacoJoints& c, double dt) {
    const std::array<double, 6> first = jointDelta(a, b), second = jointDelta(b, c);
    double largest = 0.0;
    for (int i = 0; i < 6; ++i) largest = std::max(largest, std::abs(second[i] - first[i]));
    return largest / (dt * dt);
}

/// The session: random commands to a simulated arm whose table and objects on it are seen;
/// every control step of every accepted motion judged by an envelope of its own, and its joint
/// accelerations measured.
nlohmann::json uncheckedSession(const SafetyBenchOptions& options) {
    SimulatedArm arm(simulatedArmOptionsFrom(options.params));
    const Eigen::Vector4d table(0, 0, 1, 0.0);  // the table top at the base plate's height
    arm.setTable(table);
    SafetyEnvelope judge(safetyEnvelopeOptionsFrom(options.params));
    judge.setTable(table);
    std::mt19937_64 rng(mixSeed(options.seed, 2));
    const std::vector<Eigen::Vector3d> objects = blocksOnTheTable(rng, 4);
    const ObstacleMapOptions seen = obstacleMapOptionsFrom(options.params);
    arm.setObstacles(std::make_shared<const ObstacleMap>(objects, seen, arm.state(), table));
    judge.setObstacles(std::make_shared<const ObstacleMap>(objects, seen, arm.state(), table));
    const double accelLimit =
        options.params.get(param::arm_limits_joint_accel_deg_s2) * M_PI / 180.0;
    double fastestAccel = 0.0;
    int overAccel = 0;
    int accepted = 0, refusedByEnvelope = 0, unchecked = 0;
    std::int64_t steps = 0;
    std::vector<std::string> violations;
    for (int c = 0; c < options.sessionCommands; ++c) {
        if (arm.fault().latched) arm.clearFault();
        const ArmCommandResult r = randomCommand(arm, rng, c, options.seed);
        if (!r.accepted) {
            refusedByEnvelope += r.reason.rfind("outside the safety envelope", 0) == 0;
            continue;
        }
        ++accepted;
        bool left = false;
        double motionAccel = 0.0;
        // From rest: the state before the first step is held as if for a step.
        JacoJoints before = arm.state().joints, last = before;
        for (int s = 0; s < 100000 && arm.isMoving(); ++s, ++steps) {
            arm.advance(arm.controlStepS());
            const JacoJoints now = arm.state().joints;
            motionAccel =
                std::max(motionAccel, jointAcceleration(before, last, now, arm.controlStepS()));
            before = last;
            last = now;
            if (std::string why = judge.problem(arm.state()); !why.empty() && !left) {
                left = true;
                if (violations.size() < 5) violations.push_back(why);
            }
        }
        unchecked += left;
        fastestAccel = std::max(fastestAccel, motionAccel);
        overAccel += motionAccel > accelLimit * 1.001;  // 0.1 %: rounding of the steps
    }
    return {{"commands", options.sessionCommands},
            {"accepted", accepted},
            {"refused_outside_envelope", refusedByEnvelope},
            {"refused_otherwise", options.sessionCommands - accepted - refusedByEnvelope},
            {"control_steps_judged", steps},
            {"unchecked_commands_sent", unchecked},
            {"observed_voxels", judge.obstacles()->occupiedVoxels()},
            {"joint_accel_limit_deg_s2", accelLimit * 180.0 / M_PI},
            {"max_joint_accel_deg_s2", fastestAccel * 180.0 / M_PI},
            {"motions_over_accel_limit", overAccel},
            {"first_violations", violations}};
}

nlohmann::json summary(const std::map<std::string, std::vector<double>>& ms, double pct) {
    nlohmann::json out;
    for (const auto& [name, values] : ms) out[name] = percentile(values, pct);
    return out;
}

}  // namespace

std::string runSafetyBench(const SafetyBenchOptions& options) {
    std::vector<double> estop;
    std::map<std::string, std::vector<double>> halts;
    {
        Rig rig(options);
        estop = estopLatencies(rig, options.estopTries, options.seed);
        halts = watchdogHalts(rig, options.watchdogTries);
    }
    const WatchdogOptions limits = watchdogOptionsFrom(options.params);
    const nlohmann::json session = uncheckedSession(options);
    const nlohmann::json report = {
        {"estop_tries", options.estopTries},
        {"long_stage_s", options.longStageS},
        {"estop_latency_ms_p50", percentile(estop, 50)},
        {"estop_latency_ms_p99", percentile(estop, 99)},
        {"estop_latency_ms_max", percentile(estop, 100)},
        {"watchdog_tries", options.watchdogTries},
        {"watchdog_limit_ms",
         {{"camera", limits.cameraMs},
          {"frame_age", limits.frameAgeMs},
          {"screen", limits.screenMs}}},
        {"watchdog_halt_ms_p50", summary(halts, 50)},
        {"watchdog_halt_ms_max", summary(halts, 100)},
        {"watchdog_measured_from",
         {{"camera", "the last frame the camera delivered"},
          {"frame_age", "the end of the last frame the pipeline finished (its grab is earlier)"},
          {"screen", "the last heartbeat"}}},
        {"watchdogs_per_frame",
         "lock lost and object moved halt on the frame that shows them (GraspExecution), "
         "within that frame's processing: not timed here"},
        {"unchecked_commands_sent", session["unchecked_commands_sent"]},
        {"session", session},
        {"seed", options.seed}};
    return report.dump(2);
}

}  // namespace lasergrasp::core
