#include "ui/GraspPanel.h"

#include <cmath>
#include <initializer_list>
#include <stdexcept>

#include <QGridLayout>
#include <QHBoxLayout>
#include <QMessageBox>
#include <QPointer>
#include <QVBoxLayout>

#include "ui/WorkerBridge.h"

namespace lasergrasp::ui {

const char* const GraspPanel::kNoArm =
    "There is no arm: this pipeline runs without one, so nothing can be jogged, taught or "
    "executed";
const char* const GraspPanel::kNoResult = "Waiting for the pipeline's first result";
const char* const GraspPanel::kJogWhileExecuting =
    "The arm is executing a grasp: Stop it before jogging";
const std::array<JogStep, 3> GraspPanel::kSteps{{{"1 mm / 1°", 0.001, 1.0, 0.02},
                                                 {"1 cm / 5°", 0.01, 5.0, 0.1},
                                                 {"5 cm / 15°", 0.05, 15.0, 0.25}}};
const QColor GraspPanel::kFeasible(40, 200, 80);
const QColor GraspPanel::kInfeasible(230, 40, 40);

namespace {

constexpr double kPi = 3.14159265358979323846;
const char* const kNoPipeline = "No pipeline to send commands to";
constexpr int kJogButtonMinWidthPx = 40;
constexpr int kCommandButtonMinWidthPx = 60;

/// One jog control: its axis and direction, the key that presses it and what it is called.
struct JogSpec {
    JogAxis axis;
    int sign;
    Qt::Key key;
    const char* name;  ///< object name suffix and button text, e.g. "+x"
    const char* what;  ///< for the tooltip
};

// WASD-like for the translations, the same shape on the right hand for the turns, brackets for
// the fingers; plain letters, so the shortcuts are limited to the panel (see the constructor).
constexpr std::array<JogSpec, GraspPanel::kJogButtons> kJogSpecs{{
    {JogAxis::X, -1, Qt::Key_S, "-x", "Moves the hand along -x of the arm base"},
    {JogAxis::X, +1, Qt::Key_W, "+x", "Moves the hand along +x of the arm base"},
    {JogAxis::Y, -1, Qt::Key_D, "-y", "Moves the hand along -y of the arm base"},
    {JogAxis::Y, +1, Qt::Key_A, "+y", "Moves the hand along +y of the arm base"},
    {JogAxis::Z, -1, Qt::Key_E, "-z", "Moves the hand down (-z of the arm base)"},
    {JogAxis::Z, +1, Qt::Key_Q, "+z", "Moves the hand up (+z of the arm base)"},
    {JogAxis::Roll, -1, Qt::Key_K, "-roll", "Turns the hand about its own x axis, negatively"},
    {JogAxis::Roll, +1, Qt::Key_I, "+roll", "Turns the hand about its own x axis, positively"},
    {JogAxis::Pitch, -1, Qt::Key_J, "-pitch", "Turns the hand about its own y axis, negatively"},
    {JogAxis::Pitch, +1, Qt::Key_L, "+pitch", "Turns the hand about its own y axis, positively"},
    {JogAxis::Yaw, -1, Qt::Key_O, "-yaw", "Turns the hand about its approach axis, negatively"},
    {JogAxis::Yaw, +1, Qt::Key_U, "+yaw", "Turns the hand about its approach axis, positively"},
    {JogAxis::Fingers, -1, Qt::Key_BracketLeft, "open", "Opens the three fingers"},
    {JogAxis::Fingers, +1, Qt::Key_BracketRight, "close", "Closes the three fingers"},
}};

/// find() indexes kJogSpecs by axis and sign: it must list them in JogAxis order, minus first.
constexpr bool jogSpecsInOrder() {
    for (std::size_t i = 0; i < kJogSpecs.size(); ++i) {
        if (int(kJogSpecs[i].axis) != int(i / 2) || (kJogSpecs[i].sign > 0) != (i % 2 == 1)) {
            return false;
        }
    }
    return true;
}
static_assert(jogSpecsInOrder(), "kJogSpecs must be in JogAxis order, minus before plus");

bool isExecuting(core::GraspPhase phase) {
    switch (phase) {
        case core::GraspPhase::ToPregrasp:
        case core::GraspPhase::Approach:
        case core::GraspPhase::Close:
        case core::GraspPhase::Lift:
            return true;
        default:
            return false;
    }
}

QString metres(const Eigen::Vector3d& p) {
    return QStringLiteral("(%1, %2, %3) m")
        .arg(p.x(), 0, 'f', 3)
        .arg(p.y(), 0, 'f', 3)
        .arg(p.z(), 0, 'f', 3);
}

}  // namespace

GraspPanel::GraspPanel(WorkerBridge* bridge, QWidget* parent)
    : QWidget(parent),
      bridge_(bridge),
      step_(new QComboBox(this)),
      teach_(new QPushButton(tr("Teach grasp"), this)),
      execute_(new QPushButton(tr("Execute grasp"), this)),
      stop_(new QPushButton(tr("Stop"), this)),
      plan_(new QLabel(this)),
      phase_(new QLabel(this)),
      outcome_(new QLabel(this)),
      status_(new QLabel(this)) {
    confirm_ = [this](const QString& summary) {
        return QMessageBox::question(this, tr("Execute grasp"), summary,
                                     QMessageBox::Yes | QMessageBox::No,
                                     QMessageBox::No) == QMessageBox::Yes;
    };
    // Clicking the panel's background gives it the focus, and with it the jog keys.
    setFocusPolicy(Qt::ClickFocus);
    step_->setObjectName("jogStep");
    for (const JogStep& step : kSteps) step_->addItem(QString::fromUtf8(step.label));
    step_->setCurrentIndex(kDefaultStep);
    step_->setToolTip(tr("How far one jog press moves the hand, turns it or closes the fingers"));
    teach_->setObjectName("teachGrasp");
    execute_->setObjectName("executeGrasp");
    stop_->setObjectName("stopArm");
    stop_->setStyleSheet(QStringLiteral("QPushButton:enabled { font-weight: bold; }"));
    for (QLabel* label : {plan_, phase_, outcome_, status_}) label->setWordWrap(true);
    plan_->setObjectName("graspPlan");
    phase_->setObjectName("graspPhase");
    outcome_->setObjectName("graspOutcome");
    status_->setObjectName("graspStatus");

    auto* grid = new QGridLayout;
    grid->setHorizontalSpacing(4);
    grid->setVerticalSpacing(3);
    for (std::size_t i = 0; i < kJogSpecs.size(); ++i) {
        const JogSpec& spec = kJogSpecs[i];
        const QString key = QKeySequence(spec.key).toString(QKeySequence::NativeText);
        // The row says the axis: the button only its direction (or the finger motion) and key.
        const QString what = spec.axis == JogAxis::Fingers ? QString::fromUtf8(spec.name)
                             : spec.sign < 0               ? QStringLiteral("\u2212")
                                                           : QStringLiteral("+");
        auto* button = new QPushButton(QStringLiteral("%1  %2").arg(what, key), this);
        button->setMinimumWidth(kJogButtonMinWidthPx);  // the style's 80 px would not fit a dock
        button->setObjectName(QStringLiteral("jog%1").arg(QString::fromUtf8(spec.name)));
        button->setAutoRepeat(true);  // held down, it keeps jogging as the key does
        // Plain letters as window-wide shortcuts would fire while typing a value elsewhere (a
        // combo box does not claim letter keys as a line edit does): limited to this panel.
        auto* shortcut = new QShortcut(QKeySequence(spec.key), this);
        shortcut->setContext(Qt::WidgetWithChildrenShortcut);
        jogs_[i] = {button, shortcut};
        const JogAxis axis = spec.axis;
        const int sign = spec.sign;
        connect(button, &QPushButton::clicked, this, [this, axis, sign] { jog(axis, sign); });
        connect(shortcut, &QShortcut::activated, this, [this, axis, sign, button] {
            if (button->isEnabled()) jog(axis, sign);
        });
        const int row = int(i / 2) % 3 + (spec.axis == JogAxis::Fingers ? 3 : 0);
        const int column = (spec.axis >= JogAxis::Roll && spec.axis != JogAxis::Fingers ? 3 : 0) +
                           (spec.sign > 0 ? 2 : 1);
        grid->addWidget(button, row, column);
    }
    const char* const rowNames[] = {"x", "y", "z", "roll", "pitch", "yaw"};
    for (int row = 0; row < 3; ++row) {
        grid->addWidget(new QLabel(QString::fromUtf8(rowNames[row]), this), row, 0);
        grid->addWidget(new QLabel(QString::fromUtf8(rowNames[row + 3]), this), row, 3);
    }
    grid->addWidget(new QLabel(tr("fingers"), this), 3, 0);
    grid->setColumnMinimumWidth(3, 40);

    auto* stepRow = new QHBoxLayout;
    stepRow->addWidget(new QLabel(tr("Jog step"), this));
    stepRow->addWidget(step_, 1);
    auto* buttons = new QHBoxLayout;
    for (QPushButton* button : {teach_, execute_, stop_}) {
        button->setMinimumWidth(kCommandButtonMinWidthPx);
    }
    buttons->addWidget(teach_, 1);
    buttons->addWidget(execute_, 1);
    buttons->addWidget(stop_, 1);
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(stepRow);
    layout->addLayout(grid);
    layout->addLayout(buttons);
    layout->addWidget(plan_);
    layout->addWidget(phase_);
    layout->addWidget(outcome_);
    layout->addWidget(status_);
    layout->addStretch(1);

    connect(step_, qOverload<int>(&QComboBox::currentIndexChanged), this,
            &GraspPanel::updateJogTooltips);
    connect(teach_, &QPushButton::clicked, this, &GraspPanel::teach);
    connect(execute_, &QPushButton::clicked, this, &GraspPanel::execute);
    connect(stop_, &QPushButton::clicked, this, &GraspPanel::stop);
    // Esc stops from anywhere in the window, disabled button or not: an E-stop is never refused.
    auto* stopKey = new QShortcut(QKeySequence(Qt::Key_Escape), this);
    stopKey->setContext(Qt::WindowShortcut);
    connect(stopKey, &QShortcut::activated, this, &GraspPanel::stop);
    setResult(nullptr);
}

const GraspPanel::Jog& GraspPanel::find(JogAxis axis, int sign) const {
    return jogs_[std::size_t(2 * int(axis) + (sign > 0 ? 1 : 0))];
}

QPushButton* GraspPanel::jogButton(JogAxis axis, int sign) const {
    return find(axis, sign).button;
}

QShortcut* GraspPanel::jogShortcut(JogAxis axis, int sign) const {
    return find(axis, sign).shortcut;
}

core::JogCommand GraspPanel::jogCommand(JogAxis axis, int sign) const {
    const JogStep& step = kSteps[std::size_t(std::max(0, step_->currentIndex()))];
    const double s = sign < 0 ? -1.0 : 1.0;
    core::JogCommand command;
    switch (axis) {
        case JogAxis::X:
        case JogAxis::Y:
        case JogAxis::Z:
            command.translationM[int(axis) - int(JogAxis::X)] = s * step.metres;
            break;
        case JogAxis::Roll:
        case JogAxis::Pitch:
        case JogAxis::Yaw:
            command.rotationRad[int(axis) - int(JogAxis::Roll)] = s * step.degrees * kPi / 180.0;
            break;
        case JogAxis::Fingers:
            command.fingerDelta = s * step.fingerClosure;
            break;
    }
    return command;
}

void GraspPanel::setResult(const core::FrameResultPtr& result) {
    result_ = result;
    const core::GraspResult* grasp = result_ ? result_->grasp.get() : nullptr;
    if (!grasp) {
        plan_->setText(tr(result_ ? kNoArm : kNoResult));
        plan_->setStyleSheet(QString());
        phase_->clear();
        outcome_->clear();
    } else {
        const QString plan = grasp->planStatus.empty()
                                 ? tr("Plan: none")
                                 : tr("Plan: %1").arg(QString::fromStdString(grasp->planStatus));
        plan_->setText(plan);
        const QString style =
            grasp->plan ? QStringLiteral("color: %1")
                              .arg((grasp->plan->feasible ? kFeasible : kInfeasible).name())
                        : QString();
        if (plan_->styleSheet() != style) plan_->setStyleSheet(style);
        QString phase = tr("Phase: %1").arg(QString::fromStdString(graspPhaseName(grasp->phase)));
        if (!grasp->executionStatus.empty()) {
            phase += QStringLiteral(" \u2014 ") + QString::fromStdString(grasp->executionStatus);
        }
        phase += grasp->armMoving ? tr(" (arm moving)") : tr(" (arm at rest)");
        phase_->setText(phase);
        QStringList outcome;
        if (grasp->succeeded.has_value()) {
            outcome << (*grasp->succeeded ? tr("Outcome: grasped")
                                          : tr("Outcome: failed: %1")
                                                .arg(QString::fromStdString(grasp->outcomeReason)));
        } else {
            outcome << tr("Outcome: not judged");
        }
        if (!grasp->armFault.empty()) {
            outcome << tr("Arm fault: %1").arg(QString::fromStdString(grasp->armFault));
        }
        outcome_->setText(outcome.join('\n'));
    }
    updateControls();
}

void GraspPanel::updateControls() {
    const core::GraspResult* grasp = result_ ? result_->grasp.get() : nullptr;
    QString none;
    if (!bridge_) {
        none = tr(kNoPipeline);
    } else if (!result_) {
        none = tr(kNoResult);
    } else if (!grasp) {
        none = tr(kNoArm);
    }
    const bool executing = grasp && isExecuting(grasp->phase);
    const bool canJog = none.isEmpty() && !executing;
    for (const Jog& j : jogs_) j.button->setEnabled(canJog);
    step_->setEnabled(none.isEmpty());
    if (!none.isEmpty()) {
        for (QWidget* w : std::initializer_list<QWidget*>{teach_, execute_, stop_, step_}) {
            w->setEnabled(false);
            w->setToolTip(none);
        }
        for (const Jog& j : jogs_) j.button->setToolTip(none);
        return;
    }
    step_->setToolTip(tr("How far one jog press moves the hand, turns it or closes the fingers"));
    if (canJog) {
        updateJogTooltips();
    } else {
        for (const Jog& j : jogs_) j.button->setToolTip(tr(kJogWhileExecuting));
    }
    teach_->setEnabled(grasp->canTeach);
    teach_->setToolTip(grasp->canTeach
                           ? tr("Stores the hand's pose relative to the locked object as the "
                                "grasp of its template library")
                           : QString::fromStdString(grasp->teachUnavailable));
    execute_->setEnabled(grasp->canExecute);
    execute_->setToolTip(grasp->canExecute
                             ? tr("Approaches, closes the fingers and lifts, after you confirm")
                             : QString::fromStdString(grasp->executeUnavailable));
    // Stop never waits for the arm to look busy: a result is already old when it is shown.
    stop_->setEnabled(true);
    stop_->setToolTip(tr("Halts the arm at once (Esc), whatever it is doing"));
}

void GraspPanel::updateJogTooltips() {
    if (!jogs_[0].button->isEnabled()) return;  // the disabled controls say why instead
    const JogStep& step = kSteps[std::size_t(std::max(0, step_->currentIndex()))];
    for (std::size_t i = 0; i < kJogSpecs.size(); ++i) {
        const JogSpec& spec = kJogSpecs[i];
        QString by;
        if (spec.axis == JogAxis::Fingers) {
            by = tr("by %1 of their travel").arg(step.fingerClosure, 0, 'f', 2);
        } else if (spec.axis >= JogAxis::Roll) {
            by = tr("by %1°").arg(step.degrees, 0, 'g', 3);
        } else {
            by = tr("by %1 m").arg(step.metres, 0, 'g', 3);
        }
        jogs_[i].button->setToolTip(
            tr("%1 %2 (key %3, while this panel has the focus)")
                .arg(QString::fromUtf8(spec.what), by,
                     QKeySequence(spec.key).toString(QKeySequence::NativeText)));
    }
}

void GraspPanel::jog(JogAxis axis, int sign) {
    if (jogPending_) return;  // a held key must not queue steps the arm makes after release
    jogPending_ = true;
    const core::JogCommand command = jogCommand(axis, sign);
    postCommand(tr("Jog"), Lane::Jog, [command](core::FrameProcessor& processor) {
        processor.jogArm(command);
        return std::string();
    });
}

void GraspPanel::teach() {
    postCommand(tr("Teach grasp"), Lane::Queued,
                [](core::FrameProcessor& processor) { return processor.teachGrasp(); });
}

void GraspPanel::execute() {
    const core::GraspResult* grasp = result_ ? result_->grasp.get() : nullptr;
    if (!grasp || !grasp->canExecute) return;
    if (!confirm_(planSummary(*grasp, *result_))) {
        report(core::MessageLevel::Info, tr("Execute grasp: cancelled, the arm stays put"));
        return;
    }
    postCommand(tr("Execute grasp"), Lane::Motion, [](core::FrameProcessor& processor) {
        processor.executeGrasp();
        return std::string("started; Stop halts the arm at once");
    });
}

void GraspPanel::stop() {
    if (!bridge_) return;
    bridge_->emergencyStop();
    report(core::MessageLevel::Info, tr("Stop: the arm was told to halt at once"));
}

void GraspPanel::postCommand(const QString& name, Lane lane,
                             std::function<std::string(core::FrameProcessor&)> call) {
    if (!bridge_) return;  // the controls are disabled without a bridge
    const bool isJog = lane == Lane::Jog;
    const bool moves = lane != Lane::Queued;
    const std::atomic<std::uint64_t>* stops = &bridge_->emergencyStops();
    auto job = [self = QPointer<GraspPanel>(this), name, isJog, moves, stops,
                stopsWhenAsked = stops->load(),
                call = std::move(call)](core::FrameProcessor& processor) {
        core::MessageLevel level = core::MessageLevel::Info;
        QString text;
        try {
            // A motion must never undo a Stop pressed while it waited for the worker.
            if (moves && stops->load() != stopsWhenAsked)
                throw std::runtime_error("Stop was pressed after it was asked for");
            text = QString::fromStdString(call(processor));
            if (!text.isEmpty()) text = QStringLiteral("%1: %2").arg(name, text);
        } catch (const std::runtime_error& e) {  // refused now, with a reason for the user
            level = core::MessageLevel::Warning;
            text = tr("%1 refused: %2").arg(name, QString::fromUtf8(e.what()));
        } catch (const std::exception& e) {  // cannot be done at all by this pipeline
            level = core::MessageLevel::Error;
            text = tr("%1 failed: %2").arg(name, QString::fromUtf8(e.what()));
        }
        return WorkerBridge::GuiContinuation([self, isJog, level, text] {
            if (!self) return;
            if (isJog) self->jogPending_ = false;
            if (!text.isEmpty()) self->report(level, text);
        });
    };
    bridge_->post(name, std::move(job));
}

QString GraspPanel::planSummary(const core::GraspResult& grasp, const core::FrameResult& result) {
    QStringList lines;
    if (result.lock.locked && result.lock.target) {
        lines
            << tr("Grasp the locked %1?").arg(QString::fromStdString(result.lock.target->label()));
    } else {
        lines << tr("Execute the planned grasp?");
    }
    if (!grasp.planStatus.empty()) lines << QString::fromStdString(grasp.planStatus);
    if (grasp.plan) {
        const core::GraspPlan& plan = *grasp.plan;
        const Eigen::Vector3d at = plan.grasp.translation();
        lines << tr("The hand goes to %1 in the arm base frame: pre-grasp %2 m back along the "
                    "approach, lift %3 m.")
                     .arg(metres(at))
                     .arg((plan.pregrasp.translation() - at).norm(), 0, 'f', 2)
                     .arg((plan.lift.translation() - at).norm(), 0, 'f', 2);
        if (std::isfinite(plan.tableClearanceM)) {
            lines << tr("Clear of the table by %1 m.").arg(plan.tableClearanceM, 0, 'f', 3);
        }
    }
    lines << tr(
        "The arm moves to the pre-grasp, approaches, closes the fingers and lifts. Stop "
        "halts it at once.");
    return lines.join('\n');
}

void GraspPanel::report(core::MessageLevel level, const QString& text) {
    status_->setText(text);
    emit logMessage(level, text);
}

}  // namespace lasergrasp::ui
