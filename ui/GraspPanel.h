#pragma once

#include <array>
#include <functional>

#include <QColor>
#include <QComboBox>
#include <QLabel>
#include <QPushButton>
#include <QShortcut>
#include <QWidget>

#include "grasp/GraspResult.h"
#include "runtime/FrameResult.h"
#include "runtime/Worker.h"

namespace lasergrasp::ui {

class WorkerBridge;

/// What a jog button moves: a translation along or a turn about an axis, or the fingers.
enum class JogAxis { X, Y, Z, Roll, Pitch, Yaw, Fingers };

/// One jog step size the caregiver can choose: how far a press moves, turns or closes.
struct JogStep {
    const char* label;  ///< as listed, e.g. "1 cm / 5°"
    double metres;
    double degrees;
    double fingerClosure;  ///< change of closure (0 open .. 1 closed) per press
};

/// The grasp controls: jog buttons and keys that move the hand (arm base axes, hand axes, the
/// fingers) by a chosen step, "Teach grasp", "Execute grasp" after the user confirms the plan,
/// "Stop" (and Esc anywhere in the window: the E-stop, which waits for nothing and is always
/// enabled with an arm), and the plan, execution and outcome of the newest result. Enabled from
/// the result's GraspResult; without one (no arm) everything is disabled and says why. Commands
/// run on the worker through the bridge; their answers and refusals go to the panel's status
/// line and the log; a motion asked for before a Stop is refused. Jog keys work while the panel
/// has the keyboard focus (click it), never while typing in another panel.
class GraspPanel : public QWidget {
    Q_OBJECT
public:
    /// Shown on every control when the pipeline has no arm.
    static const char* const kNoArm;
    /// Shown before the first result arrives.
    static const char* const kNoResult;
    /// Why jogging is disabled during an execution.
    static const char* const kJogWhileExecuting;
    /// The step sizes offered; index kDefaultStep is chosen at start.
    static const std::array<JogStep, 3> kSteps;
    static constexpr int kDefaultStep = 1;
    /// The number of jog buttons: - and + for six axes and the fingers.
    static constexpr int kJogButtons = 14;
    /// The colour of a feasible plan (its status line, the planned gripper in the cloud view).
    static const QColor kFeasible;
    /// The colour of an infeasible plan.
    static const QColor kInfeasible;

    /// Asks the user whether to execute the plan `summary` describes; true to go ahead.
    using ConfirmExecute = std::function<bool(const QString& summary)>;

    /// Posts commands through `bridge` (none: every control stays disabled); the bridge must
    /// outlive the panel. Execution is confirmed by a QMessageBox question.
    explicit GraspPanel(WorkerBridge* bridge = nullptr, QWidget* parent = nullptr);

    /// Replaces the confirmation asked before executing (tests, a dwell or switch confirmation).
    void setConfirmExecute(ConfirmExecute confirm) { confirm_ = std::move(confirm); }
    /// Takes the newest result: enables the controls from its GraspResult and shows its status.
    void setResult(const core::FrameResultPtr& result);

    /// The jog button of an axis in a direction (sign < 0: minus, else plus).
    QPushButton* jogButton(JogAxis axis, int sign) const;
    /// Its keyboard shortcut.
    QShortcut* jogShortcut(JogAxis axis, int sign) const;
    /// The jog step size choice (kSteps).
    QComboBox* stepBox() const { return step_; }
    /// The command buttons.
    QPushButton* teachButton() const { return teach_; }
    QPushButton* executeButton() const { return execute_; }
    QPushButton* stopButton() const { return stop_; }
    /// The planner's one line (GraspResult::planStatus).
    QLabel* planLabel() const { return plan_; }
    /// The execution's phase and status.
    QLabel* phaseLabel() const { return phase_; }
    /// Whether the simulated grasp held, and why not; the arm's fault when it has one.
    QLabel* outcomeLabel() const { return outcome_; }
    /// The answer to the last command (teach, execute, jog refusals, stop).
    QLabel* statusLabel() const { return status_; }
    /// The JogCommand a press of (axis, sign) sends at the chosen step.
    core::JogCommand jogCommand(JogAxis axis, int sign) const;
    /// The text of the execute confirmation for a plan: where the hand goes and what it does.
    static QString planSummary(const core::GraspResult& grasp, const core::FrameResult& result);

signals:
    /// A message for the log.
    void logMessage(lasergrasp::core::MessageLevel level, const QString& text);

private:
    struct Jog {
        QPushButton* button = nullptr;
        QShortcut* shortcut = nullptr;
    };

    void jog(JogAxis axis, int sign);
    void teach();
    void execute();
    void stop();
    /// How a command goes to the worker: behind the queued ones; as a motion, which is refused
    /// when Stop was pressed after it was asked for; or as a jog, the one motion allowed on the
    /// worker at a time.
    enum class Lane { Queued, Motion, Jog };
    /// Runs `call` on the worker and reports its message (when not empty) or its refusal.
    void postCommand(const QString& name, Lane lane,
                     std::function<std::string(core::FrameProcessor&)> call);
    void updateJogTooltips();
    void updateControls();
    /// Shows `text` in the status line and logs it.
    void report(core::MessageLevel level, const QString& text);
    /// The jog control of (axis, sign).
    const Jog& find(JogAxis axis, int sign) const;

    WorkerBridge* bridge_;
    ConfirmExecute confirm_;
    core::FrameResultPtr result_;
    bool jogPending_ = false;  ///< a jog is on the worker: presses meanwhile are dropped

    std::array<Jog, kJogButtons> jogs_;
    QComboBox* step_;
    QPushButton* teach_;
    QPushButton* execute_;
    QPushButton* stop_;
    QLabel* plan_;
    QLabel* phase_;
    QLabel* outcome_;
    QLabel* status_;
};

}  // namespace lasergrasp::ui
