#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <QLineEdit>
#include <QTest>
#include <QVBoxLayout>

#include "DemoGrasps.h"
#include "ShownTooltip.h"
#include "sim/SimulatedArm.h"
#include "ui/GraspPanel.h"
#include "ui/WorkerBridge.h"

namespace lasergrasp::ui {
namespace {

using test::shownTooltip;
constexpr int kTimeoutMs = 10000;
constexpr double kPi = 3.14159265358979323846;

/// A pipeline with an arm that records the arm commands it gets, in order, and refuses the ones
/// the test tells it to, as the real one refuses with a message.
class RecordingArmProcessor : public core::FrameProcessor {
public:
    core::FrameResult process(const core::FramePtr&) override { return {}; }
    void jogArm(const core::JogCommand& command) override {
        const std::lock_guard<std::mutex> lock(mutex_);
        calls_.push_back("jog");
        jogs_.push_back(command);
    }
    std::string teachGrasp() override {
        record("teach");
        if (!refusal_.empty()) throw std::runtime_error(refusal_);
        return "taught grasp saved for 'cup' in /tmp/cup";
    }
    void executeGrasp() override { record("execute"); }
    void stopArm() override { record("stop"); }
    void emergencyStop(core::StopCause) override { record("emergency stop"); }  // the GUI thread's

    /// Makes teachGrasp() refuse with `message` (empty: accept). Before the command runs only.
    void refuseTeaching(const std::string& message) {
        const std::lock_guard<std::mutex> lock(mutex_);
        refusal_ = message;
    }
    std::vector<std::string> calls() const {
        const std::lock_guard<std::mutex> lock(mutex_);
        return calls_;
    }
    std::vector<core::JogCommand> jogs() const {
        const std::lock_guard<std::mutex> lock(mutex_);
        return jogs_;
    }

private:
    void record(const char* call) {
        const std::lock_guard<std::mutex> lock(mutex_);
        calls_.push_back(call);
    }
    mutable std::mutex mutex_;
    std::vector<std::string> calls_;
    std::vector<core::JogCommand> jogs_;
    std::string refusal_;
};

/// The feasible top-down plan of the demo cup, the arm at home.
core::GraspResult feasible() {
    return test::demoGraspResult(test::demoCupTopDownPlan(), core::ArmState{core::homePose(), {}});
}

/// A grasp panel on a running worker (no frame source: commands only) with the recording arm.
class GraspPanelTest : public ::testing::Test {
protected:
    void SetUp() override {
        auto processor = std::make_unique<RecordingArmProcessor>();
        arm_ = processor.get();  // owned by the worker, alive as long as the bridge
        bridge_ = std::make_unique<WorkerBridge>(nullptr, std::move(processor));
        bridge_->start();
        panel_ = std::make_unique<GraspPanel>(bridge_.get());
        QObject::connect(panel_.get(), &GraspPanel::logMessage,
                         [this](core::MessageLevel level, const QString& text) {
                             log_ << QStringLiteral("%1: %2").arg(int(level)).arg(text);
                         });
        panel_->show();
    }
    void TearDown() override {
        panel_.reset();
        bridge_.reset();
    }

    void show(const core::GraspResult& grasp) {
        panel_->setResult(test::withGrasp(nullptr, grasp));
    }

    /// Waits until every command posted so far has run and handed back its continuation.
    void waitForWorker() {
        bool done = false;
        bridge_->post("test marker",
                      [&done](core::FrameProcessor&) { return [&done] { done = true; }; });
        ASSERT_TRUE(QTest::qWaitFor([&] { return done; }, kTimeoutMs));
    }

    RecordingArmProcessor* arm_ = nullptr;
    std::unique_ptr<WorkerBridge> bridge_;
    std::unique_ptr<GraspPanel> panel_;
    QStringList log_;
};

std::vector<QWidget*> allControls(const GraspPanel& panel) {
    std::vector<QWidget*> controls{panel.stepBox(), panel.teachButton(), panel.executeButton(),
                                   panel.stopButton()};
    for (const JogAxis axis : {JogAxis::X, JogAxis::Y, JogAxis::Z, JogAxis::Roll, JogAxis::Pitch,
                               JogAxis::Yaw, JogAxis::Fingers}) {
        controls.push_back(panel.jogButton(axis, -1));
        controls.push_back(panel.jogButton(axis, +1));
    }
    return controls;
}

TEST_F(GraspPanelTest, WithoutAnArmEverythingIsDisabledAndSaysSo) {
    for (QWidget* control : allControls(*panel_)) {
        EXPECT_FALSE(control->isEnabled()) << control->objectName().toStdString();
        EXPECT_EQ(control->toolTip(), GraspPanel::kNoResult);
    }
    panel_->setResult(std::make_shared<core::FrameResult>());  // a result without an arm
    for (QWidget* control : allControls(*panel_)) {
        SCOPED_TRACE(control->objectName().toStdString());
        EXPECT_FALSE(control->isEnabled());
        EXPECT_EQ(control->toolTip(), GraspPanel::kNoArm);
    }
    EXPECT_EQ(shownTooltip(*panel_->executeButton()), GraspPanel::kNoArm);
    EXPECT_EQ(panel_->planLabel()->text(), GraspPanel::kNoArm);
    EXPECT_EQ(panel_->executeButton()->text(), "Execute grasp");
    EXPECT_EQ(panel_->stopButton()->text(), "Stop");

    // An arm shown once and then gone again disables everything again.
    show(feasible());
    EXPECT_TRUE(panel_->executeButton()->isEnabled());
    panel_->setResult(std::make_shared<core::FrameResult>());
    EXPECT_FALSE(panel_->executeButton()->isEnabled());
    EXPECT_FALSE(panel_->jogButton(JogAxis::X, +1)->isEnabled());
}

TEST_F(GraspPanelTest, ControlsFollowTheGraspResultAndDisabledOnesSayWhy) {
    core::GraspResult unlocked;
    unlocked.planStatus = "no object locked";
    unlocked.teachUnavailable = "Lock an object with the laser first";
    unlocked.executeUnavailable = "No plan: no object locked";
    show(unlocked);
    EXPECT_TRUE(panel_->jogButton(JogAxis::Z, -1)->isEnabled());
    EXPECT_TRUE(panel_->jogButton(JogAxis::Fingers, +1)->isEnabled());
    EXPECT_FALSE(panel_->teachButton()->isEnabled());
    EXPECT_EQ(panel_->teachButton()->toolTip(), "Lock an object with the laser first");
    EXPECT_EQ(shownTooltip(*panel_->teachButton()), panel_->teachButton()->toolTip());
    EXPECT_FALSE(panel_->executeButton()->isEnabled());
    EXPECT_EQ(panel_->executeButton()->toolTip(), "No plan: no object locked");
    // Stop is enabled with the arm at rest too: the result shown is already old.
    EXPECT_TRUE(panel_->stopButton()->isEnabled());
    EXPECT_EQ(panel_->stopButton()->toolTip(), "Halts the arm at once (Esc), whatever it is doing");
    EXPECT_EQ(panel_->planLabel()->text(), "Plan: no object locked");
    EXPECT_EQ(panel_->phaseLabel()->text(), "Phase: idle (arm at rest)");
    EXPECT_EQ(panel_->outcomeLabel()->text(), "Outcome: not judged");

    const core::GraspResult ready = feasible();
    ASSERT_TRUE(ready.plan && ready.plan->feasible) << ready.plan->detail;
    show(ready);
    EXPECT_TRUE(panel_->teachButton()->isEnabled());
    EXPECT_TRUE(panel_->executeButton()->isEnabled());
    EXPECT_TRUE(panel_->stopButton()->isEnabled());
    EXPECT_TRUE(panel_->planLabel()->text().startsWith("Plan: feasible: clear of the table by"));
    EXPECT_TRUE(panel_->planLabel()->styleSheet().contains(GraspPanel::kFeasible.name()));

    core::GraspResult executing = ready;
    executing.phase = core::GraspPhase::Approach;
    executing.executionStatus = "approach: 0.04 m to go";
    executing.armMoving = true;
    executing.canExecute = false;
    executing.executeUnavailable = "a grasp is executing";
    executing.canTeach = false;
    executing.teachUnavailable = "the arm is executing a grasp";
    show(executing);
    EXPECT_TRUE(panel_->stopButton()->isEnabled());
    EXPECT_FALSE(panel_->executeButton()->isEnabled());
    EXPECT_EQ(panel_->executeButton()->toolTip(), "a grasp is executing");
    for (const JogAxis axis : {JogAxis::X, JogAxis::Yaw, JogAxis::Fingers}) {
        EXPECT_FALSE(panel_->jogButton(axis, +1)->isEnabled());
        EXPECT_EQ(panel_->jogButton(axis, +1)->toolTip(), GraspPanel::kJogWhileExecuting);
    }
    EXPECT_EQ(panel_->phaseLabel()->text(),
              "Phase: approach \u2014 approach: 0.04 m to go (arm moving)");

    core::GraspResult failed = ready;
    failed.phase = core::GraspPhase::Failed;
    failed.succeeded = false;
    failed.outcomeReason = "no thumb contact";
    failed.armFault = "joint 2 beyond its limit";
    show(failed);
    EXPECT_EQ(panel_->outcomeLabel()->text(),
              "Outcome: failed: no thumb contact\nArm fault: joint 2 beyond its limit");
    EXPECT_TRUE(panel_->stopButton()->isEnabled());  // ended, at rest: still enabled

    const core::GraspResult infeasible =
        test::demoGraspResult(test::demoForkSidePlan(), core::ArmState{core::homePose(), {}});
    show(infeasible);
    EXPECT_FALSE(panel_->executeButton()->isEnabled());
    EXPECT_EQ(panel_->executeButton()->toolTip(),
              "the plan is not feasible: collides with the table");
    EXPECT_TRUE(panel_->planLabel()->styleSheet().contains(GraspPanel::kInfeasible.name()));
}

/// What each jog button sends at the default step of 1 cm / 5 degrees / 0.1 closure.
core::JogCommand expectedJog(JogAxis axis, int sign, double metres = 0.01, double degrees = 5.0,
                             double closure = 0.1) {
    core::JogCommand c;
    const int i = int(axis);
    if (axis == JogAxis::Fingers) {
        c.fingerDelta = sign * closure;
    } else if (i < 3) {
        c.translationM[i] = sign * metres;
    } else {
        c.rotationRad[i - 3] = sign * degrees * kPi / 180.0;
    }
    return c;
}

void expectSameJog(const core::JogCommand& actual, const core::JogCommand& expected) {
    EXPECT_TRUE(actual.translationM.isApprox(expected.translationM, 1e-12) ||
                (actual.translationM.isZero() && expected.translationM.isZero()))
        << actual.translationM.transpose();
    EXPECT_TRUE(actual.rotationRad.isApprox(expected.rotationRad, 1e-12) ||
                (actual.rotationRad.isZero() && expected.rotationRad.isZero()))
        << actual.rotationRad.transpose();
    EXPECT_DOUBLE_EQ(actual.fingerDelta, expected.fingerDelta);
}

const std::vector<std::pair<JogAxis, int>>& everyJog() {
    static const std::vector<std::pair<JogAxis, int>> all = [] {
        std::vector<std::pair<JogAxis, int>> v;
        for (int a = 0; a <= int(JogAxis::Fingers); ++a) {
            v.emplace_back(JogAxis(a), -1);
            v.emplace_back(JogAxis(a), +1);
        }
        return v;
    }();
    return all;
}

TEST_F(GraspPanelTest, EachJogButtonSendsItsStepAndTheStepSizeScalesIt) {
    show(feasible());
    EXPECT_EQ(panel_->stepBox()->currentText(), QString::fromUtf8("1 cm / 5°"));
    for (const auto& [axis, sign] : everyJog()) {
        QTest::mouseClick(panel_->jogButton(axis, sign), Qt::LeftButton);
        waitForWorker();
    }
    const auto jogs = arm_->jogs();
    ASSERT_EQ(jogs.size(), everyJog().size());
    for (std::size_t i = 0; i < jogs.size(); ++i) {
        SCOPED_TRACE(panel_->jogButton(everyJog()[i].first, everyJog()[i].second)
                         ->objectName()
                         .toStdString());
        expectSameJog(jogs[i], expectedJog(everyJog()[i].first, everyJog()[i].second));
    }
    EXPECT_TRUE(panel_->jogButton(JogAxis::X, +1)->toolTip().contains("by 0.01 m (key W"))
        << panel_->jogButton(JogAxis::X, +1)->toolTip().toStdString();
    panel_->stepBox()->setCurrentIndex(2);  // 5 cm / 15 degrees
    EXPECT_TRUE(panel_->jogButton(JogAxis::Yaw, -1)->toolTip().contains("by 15°"));
    QTest::mouseClick(panel_->jogButton(JogAxis::Z, -1), Qt::LeftButton);
    QTest::mouseClick(panel_->jogButton(JogAxis::Pitch, +1), Qt::LeftButton);  // while pending
    waitForWorker();
    QTest::mouseClick(panel_->jogButton(JogAxis::Pitch, +1), Qt::LeftButton);
    waitForWorker();
    const auto scaled = arm_->jogs();
    // The second click came while the first jog was still on the worker: dropped.
    ASSERT_EQ(scaled.size(), jogs.size() + 2);
    expectSameJog(scaled[jogs.size()], expectedJog(JogAxis::Z, -1, 0.05, 15.0, 0.25));
    expectSameJog(scaled[jogs.size() + 1], expectedJog(JogAxis::Pitch, +1, 0.05, 15.0, 0.25));
    EXPECT_TRUE(log_.isEmpty()) << log_.join('\n').toStdString();  // accepted jogs are silent
}

TEST_F(GraspPanelTest, KeysJogWhileThePanelHasTheFocusButNotWhileTypingElsewhere) {
    // The panel beside a text field and a combo box, as in the main window's parameter panel.
    panel_.reset();
    QWidget window;
    auto* layout = new QVBoxLayout(&window);
    auto* field = new QLineEdit(&window);
    auto* choice = new QComboBox(&window);
    choice->addItems({"wide", "narrow"});
    auto* panel = new GraspPanel(bridge_.get(), &window);
    layout->addWidget(field);
    layout->addWidget(choice);
    layout->addWidget(panel);
    window.show();
    window.activateWindow();
    ASSERT_TRUE(QTest::qWaitForWindowActive(&window));
    panel->setResult(test::withGrasp(nullptr, feasible()));

    const std::vector<std::pair<Qt::Key, std::pair<JogAxis, int>>> keys{
        {Qt::Key_W, {JogAxis::X, +1}},
        {Qt::Key_S, {JogAxis::X, -1}},
        {Qt::Key_A, {JogAxis::Y, +1}},
        {Qt::Key_D, {JogAxis::Y, -1}},
        {Qt::Key_Q, {JogAxis::Z, +1}},
        {Qt::Key_E, {JogAxis::Z, -1}},
        {Qt::Key_I, {JogAxis::Roll, +1}},
        {Qt::Key_K, {JogAxis::Roll, -1}},
        {Qt::Key_L, {JogAxis::Pitch, +1}},
        {Qt::Key_J, {JogAxis::Pitch, -1}},
        {Qt::Key_U, {JogAxis::Yaw, +1}},
        {Qt::Key_O, {JogAxis::Yaw, -1}},
        {Qt::Key_BracketRight, {JogAxis::Fingers, +1}},
        {Qt::Key_BracketLeft, {JogAxis::Fingers, -1}}};
    panel->jogButton(JogAxis::X, +1)->setFocus();
    for (const auto& [key, jog] : keys) {
        QTest::keyClick(panel->jogButton(JogAxis::X, +1), key);
        waitForWorker();
    }
    auto jogs = arm_->jogs();
    ASSERT_EQ(jogs.size(), keys.size());
    for (std::size_t i = 0; i < keys.size(); ++i) {
        SCOPED_TRACE(QKeySequence(keys[i].first).toString().toStdString());
        expectSameJog(jogs[i], expectedJog(keys[i].second.first, keys[i].second.second));
        EXPECT_EQ(panel->jogShortcut(keys[i].second.first, keys[i].second.second)->key(),
                  QKeySequence(keys[i].first));
    }

    field->setFocus();
    QTest::keyClicks(field, "wasd");
    choice->setCurrentIndex(1);
    choice->setFocus();
    QTest::keyClick(choice, Qt::Key_W);  // the combo box's own key search gets it
    waitForWorker();
    EXPECT_EQ(field->text(), "wasd");
    EXPECT_EQ(choice->currentText(), "wide");
    EXPECT_EQ(arm_->jogs().size(), keys.size()) << "a key typed outside the panel jogged the arm";
}

TEST_F(GraspPanelTest, ExecuteRunsOnlyAfterTheUserConfirmsThePlan) {
    const core::GraspResult ready = feasible();
    show(ready);
    QStringList asked;
    bool answer = false;
    panel_->setConfirmExecute([&](const QString& summary) {
        asked << summary;
        return answer;
    });
    QTest::mouseClick(panel_->executeButton(), Qt::LeftButton);
    waitForWorker();
    ASSERT_EQ(asked.size(), 1);
    EXPECT_TRUE(arm_->calls().empty()) << "executed although the user said no";
    EXPECT_EQ(panel_->statusLabel()->text(), "Execute grasp: cancelled, the arm stays put");
    EXPECT_TRUE(asked[0].contains(QString::fromStdString(ready.planStatus)));
    EXPECT_TRUE(asked[0].contains("pre-grasp 0.10 m back along the approach, lift 0.10 m"))
        << asked[0].toStdString();

    answer = true;
    QTest::mouseClick(panel_->executeButton(), Qt::LeftButton);
    waitForWorker();
    EXPECT_EQ(asked.size(), 2);
    EXPECT_EQ(arm_->calls(), std::vector<std::string>{"execute"});
    EXPECT_TRUE(panel_->statusLabel()->text().startsWith("Execute grasp: started"));

    // Disabled (an infeasible plan): a click does nothing and asks nothing.
    show(test::demoGraspResult(test::demoForkSidePlan(), ready.arm));
    QTest::mouseClick(panel_->executeButton(), Qt::LeftButton);
    waitForWorker();
    EXPECT_EQ(asked.size(), 2);
    EXPECT_EQ(arm_->calls().size(), 1u);
}

TEST_F(GraspPanelTest, StopWaitsForNothingAndAMotionAskedBeforeItIsRefused) {
    core::GraspResult moving = feasible();
    moving.phase = core::GraspPhase::ToPregrasp;
    moving.armMoving = true;
    moving.canTeach = true;  // lets the test queue a command behind a busy worker
    show(moving);
    panel_->activateWindow();
    ASSERT_TRUE(QTest::qWaitForWindowActive(panel_.get()));
    panel_->setConfirmExecute([](const QString&) { return true; });
    // Hold the worker in a command, queue an execute and a teach behind it, then press Esc.
    std::atomic<bool> release{false};
    bridge_->post("hold", [&release](core::FrameProcessor&) {
        while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        return WorkerBridge::GuiContinuation();
    });
    show(feasible());
    QTest::mouseClick(panel_->executeButton(), Qt::LeftButton);
    QTest::mouseClick(panel_->teachButton(), Qt::LeftButton);
    QTest::keyClick(panel_->window(), Qt::Key_Escape);
    // The stop reached the arm while the worker was still busy.
    EXPECT_EQ(arm_->calls(), (std::vector<std::string>{"emergency stop"}));
    release = true;
    waitForWorker();
    // The execute asked for before the stop does not run; the teach moves nothing and does.
    EXPECT_EQ(arm_->calls(), (std::vector<std::string>{"emergency stop", "teach"}));
    EXPECT_TRUE(log_.contains("0: Stop: the arm was told to halt at once"))
        << log_.join('\n').toStdString();
    EXPECT_TRUE(log_.contains("1: Execute grasp refused: Stop was pressed after it was asked for"))
        << log_.join('\n').toStdString();
    // Asked for after the stop, it runs.
    QTest::mouseClick(panel_->executeButton(), Qt::LeftButton);
    waitForWorker();
    EXPECT_EQ(arm_->calls().back(), "execute");
}

/// A pipeline whose E-stop halts a simulated arm.
class SimulatedArmProcessor : public core::FrameProcessor {
public:
    core::FrameResult process(const core::FramePtr&) override { return {}; }
    void emergencyStop(core::StopCause cause) override { arm.stop(cause); }
    core::SimulatedArm arm;  ///< driven by the test thread, its owner
};

TEST(GraspPanelEmergencyStopTest, EscHaltsTheArmWithin50MsWhileTheWorkerIsBusy) {
    auto processor = std::make_unique<SimulatedArmProcessor>();
    core::SimulatedArm& arm = processor->arm;
    WorkerBridge bridge(nullptr, std::move(processor));
    bridge.start();
    GraspPanel panel(&bridge);
    panel.show();
    panel.activateWindow();
    ASSERT_TRUE(QTest::qWaitForWindowActive(&panel));
    panel.setResult(test::withGrasp(nullptr, feasible()));
    // Keep the worker busy for the whole measurement, as a slow frame (a pose estimate) would,
    // and let it go however the test ends.
    std::atomic<bool> release{false};
    bridge.post("slow frame", [&release](core::FrameProcessor&) {
        while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        return WorkerBridge::GuiContinuation();
    });
    const std::shared_ptr<void> releaseAtExit(nullptr, [&release](void*) { release = true; });
    core::JacoJoints away = arm.state().joints;
    away.q[0] += 0.5;
    std::vector<double> latencyMs;
    for (int attempt = 0; attempt < 100; ++attempt) {
        arm.clearFault();
        ASSERT_TRUE(arm.moveToJoints(away, 0.5).accepted);
        arm.advance(arm.controlStepS());
        ASSERT_TRUE(arm.isMoving());
        const auto pressed = std::chrono::steady_clock::now();
        QTest::keyClick(panel.window(), Qt::Key_Escape);
        while (arm.isMoving() || !arm.fault().latched) {
            ASSERT_LT(std::chrono::steady_clock::now() - pressed, std::chrono::seconds(1));
        }
        latencyMs.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - pressed)
                .count());
        arm.advance(arm.controlStepS());  // the driver takes the stop: no motion after it
    }
    std::sort(latencyMs.begin(), latencyMs.end());
    EXPECT_LE(latencyMs[98], 50.0) << "p99 of 100 stops";
    std::printf("E-stop, key to halted arm: p50 %.3f ms, p99 %.3f ms\n", latencyMs[49],
                latencyMs[98]);
}

TEST_F(GraspPanelTest, TeachReportsTheAnswerOrTheRefusalInThePanelAndTheLog) {
    show(feasible());
    QTest::mouseClick(panel_->teachButton(), Qt::LeftButton);
    waitForWorker();
    EXPECT_EQ(panel_->statusLabel()->text(),
              "Teach grasp: taught grasp saved for 'cup' in /tmp/cup");
    arm_->refuseTeaching("no object locked");
    QTest::mouseClick(panel_->teachButton(), Qt::LeftButton);
    waitForWorker();
    EXPECT_EQ(panel_->statusLabel()->text(), "Teach grasp refused: no object locked");
    EXPECT_EQ(log_, (QStringList{"0: Teach grasp: taught grasp saved for 'cup' in /tmp/cup",
                                 "1: Teach grasp refused: no object locked"}));
}

TEST(GraspPanelWithoutArmTest, APipelineWithoutAnArmReportsAnErrorNotACrash) {
    // The base FrameProcessor throws std::logic_error: a pipeline that publishes a grasp result
    // but has no arm behind it is a programming error, reported as such.
    class NoArm : public core::FrameProcessor {
        core::FrameResult process(const core::FramePtr&) override { return {}; }
    };
    WorkerBridge bridge(nullptr, std::make_unique<NoArm>());
    bridge.start();
    GraspPanel panel(&bridge);
    QStringList log;
    QObject::connect(&panel, &GraspPanel::logMessage,
                     [&log](core::MessageLevel level, const QString& text) {
                         log << QStringLiteral("%1: %2").arg(int(level)).arg(text);
                     });
    panel.show();
    panel.setResult(test::withGrasp(nullptr, feasible()));
    QTest::mouseClick(panel.jogButton(JogAxis::X, +1), Qt::LeftButton);
    ASSERT_TRUE(QTest::qWaitFor([&] { return !log.isEmpty(); }, kTimeoutMs));
    EXPECT_EQ(log.first(), "2: Jog failed: this pipeline has no arm to jog");
    // The failed jog no longer counts as pending: the next press is sent.
    QTest::mouseClick(panel.jogButton(JogAxis::X, +1), Qt::LeftButton);
    ASSERT_TRUE(QTest::qWaitFor([&] { return log.size() == 2; }, kTimeoutMs));

    GraspPanel unbridged;
    unbridged.setResult(test::withGrasp(nullptr, feasible()));
    EXPECT_FALSE(unbridged.executeButton()->isEnabled());
    EXPECT_FALSE(unbridged.executeButton()->toolTip().isEmpty());
}

}  // namespace
}  // namespace lasergrasp::ui
