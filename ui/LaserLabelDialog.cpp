#include "ui/LaserLabelDialog.h"

#include <stdexcept>

#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

#include "runtime/Pipeline.h"
#include "ui/ImageView.h"
#include "ui/WorkerBridge.h"

namespace lasergrasp::ui {

namespace {
constexpr float kMarkPx = 7.0f;  ///< side of the box drawn at a labelled dot
}  // namespace

LaserLabelDialog::LaserLabelDialog(std::unique_ptr<core::FrameSource> recording,
                                   const core::ParameterSet& params, const QString& labelsPath,
                                   QWidget* parent)
    : QDialog(parent),
      recording_(std::move(recording)),
      pipeline_(std::make_unique<core::Pipeline>(params)),
      labelsPath_(labelsPath),
      view_(new ImageView(this)),
      status_(new QLabel(this)),
      previous_(new QPushButton(tr("< Previous"), this)),
      next_(new QPushButton(tr("Next >"), this)) {
    if (!recording_ || !recording_->playback()) {
        throw std::invalid_argument("labelling needs a recording, not a live source");
    }
    setWindowTitle(tr("Label laser: %1").arg(QString::fromStdString(recording_->name())));
    frameCount_ = recording_->info().frameCount;
    recording_->playback()->setPaused(false);
    auto* noDot = new QPushButton(tr("No dot"), this);
    auto* saveButton = new QPushButton(tr("Save"), this);
    previous_->setShortcut(Qt::Key_Left);
    next_->setShortcut(Qt::Key_Right);
    noDot->setShortcut(Qt::Key_N);
    saveButton->setShortcut(QKeySequence::Save);
    noDot->setToolTip(tr("This frame shows no laser dot (N)"));
    view_->setMinimumSize(480, 360);
    view_->setToolTip(tr("Click the dot's centre"));
    auto* buttons = new QHBoxLayout;
    for (QPushButton* b : {previous_, next_, noDot, saveButton}) buttons->addWidget(b);
    auto* layout = new QVBoxLayout(this);
    layout->addWidget(view_, 1);
    layout->addWidget(status_);
    layout->addLayout(buttons);
    connect(previous_, &QPushButton::clicked, this, [this] {
        if (current_ > 0) showFrame(current_ - 1);
    });
    connect(next_, &QPushButton::clicked, this, [this] { showFrame(current_ + 1); });
    connect(noDot, &QPushButton::clicked, this, &LaserLabelDialog::markNoDot);
    connect(saveButton, &QPushButton::clicked, this, &LaserLabelDialog::save);
    connect(view_, &ImageView::imagePointClicked, this, &LaserLabelDialog::markDot);
    if (QFileInfo::exists(labelsPath_)) {
        try {
            labels_ = core::readLaserLabels(labelsPath_.toStdString());
        } catch (const std::exception& e) {
            status_->setText(tr("Not loaded: %1").arg(e.what()));
        }
    }
    showFrame(0);
}

LaserLabelDialog::~LaserLabelDialog() = default;

void LaserLabelDialog::showFrame(std::uint64_t index) {
    if (frameCount_ > 0 && index >= frameCount_) index = frameCount_ - 1;
    recording_->playback()->seek(index);
    const auto frame = recording_->grab();
    if (!frame) {
        status_->setText(tr("Frame %1 cannot be read: %2")
                             .arg(index)
                             .arg(QString::fromStdString(recording_->lastError())));
        return;
    }
    current_ = frame->sequence;
    // The detector runs on every frame shown, in the order shown, as the live pipeline would.
    const core::FrameResult result =
        pipeline_->process(std::make_shared<const core::Frame>(*frame));
    if (!labels_.count(current_)) {
        const auto& laser = result.detections.laser;
        labels_[current_] = {laser.has_value(), laser ? laser->centre() : cv::Point2f(),
                             std::nullopt};
        fromDetector_[current_] = true;
    }
    view_->setImage(WorkerBridge::toQImage(frame->color));
    previous_->setEnabled(current_ > 0);
    next_->setEnabled(current_ + 1 < frameCount_);
    showLabel();
}

void LaserLabelDialog::markDot(const QPointF& pixel) {
    labels_[current_] = {true, cv::Point2f(float(pixel.x()), float(pixel.y())), std::nullopt};
    fromDetector_.erase(current_);
    showLabel();
}

void LaserLabelDialog::markNoDot() {
    labels_[current_] = {false, {}, std::nullopt};
    fromDetector_.erase(current_);
    showLabel();
}

bool LaserLabelDialog::save() {
    try {
        core::writeLaserLabels(labelsPath_.toStdString(), labels_);
    } catch (const std::exception& e) {
        status_->setText(tr("Not saved: %1").arg(e.what()));
        return false;
    }
    status_->setText(tr("Saved %1 labels to %2").arg(labels_.size()).arg(labelsPath_));
    return true;
}

void LaserLabelDialog::showLabel() {
    const core::LaserLabel& label = labels_.at(current_);
    core::Detections marks;
    if (label.visible) {
        core::Detection dot;
        dot.laser = true;
        dot.score = 1.0f;
        dot.box =
            cv::Rect2f(label.pixel.x - kMarkPx / 2, label.pixel.y - kMarkPx / 2, kMarkPx, kMarkPx);
        marks.laser = dot;
    }
    view_->setDetections(marks, core::LockState{});
    const QString who = fromDetector_.count(current_) ? tr("detector, not checked") : tr("you");
    status_->setText(
        label.visible
            ? tr("Frame %1 / %2: dot at (%3, %4), by %5")
                  .arg(current_ + 1)
                  .arg(frameCount_)
                  .arg(double(label.pixel.x), 0, 'f', 1)
                  .arg(double(label.pixel.y), 0, 'f', 1)
                  .arg(who)
            : tr("Frame %1 / %2: no dot, by %3").arg(current_ + 1).arg(frameCount_).arg(who));
}

}  // namespace lasergrasp::ui
