#include "ui/TransportBar.h"

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSlider>

#include "ui/WorkerBridge.h"

namespace lasergrasp::ui {

TransportBar::TransportBar(WorkerBridge& bridge, QWidget* parent)
    : QWidget(parent),
      bridge_(bridge),
      playPause_(new QPushButton(tr("Pause"), this)),
      step_(new QPushButton(tr("Step"), this)),
      position_(new QSlider(Qt::Horizontal, this)),
      label_(new QLabel(this)),
      loop_(new QCheckBox(tr("Loop"), this)),
      speed_(new QComboBox(this)) {
    setObjectName("transportBar");
    auto* layout = new QHBoxLayout(this);
    layout->setContentsMargins(4, 2, 4, 2);
    for (QWidget* w :
         std::initializer_list<QWidget*>{playPause_, step_, position_, label_, loop_, speed_}) {
        layout->addWidget(w);
    }
    layout->setStretchFactor(position_, 1);
    playPause_->setToolTip(tr("Pause or resume the recording (Space)"));
    playPause_->setShortcut(Qt::Key_Space);
    step_->setToolTip(tr("While paused: the next frame only (Right)"));
    step_->setShortcut(Qt::Key_Right);
    position_->setToolTip(tr("Drag to seek"));
    speed_->addItems({tr("Real time"), tr("2x real time"), tr("Every frame")});
    speed_->setToolTip(tr("Every frame: each frame is processed, as fast as the pipeline goes"));
    connect(playPause_, &QPushButton::clicked, this, &TransportBar::togglePause);
    connect(step_, &QPushButton::clicked, this, [this] {
        if (auto* p = bridge_.playback()) p->step();
    });
    connect(position_, &QSlider::sliderReleased, this, [this] {
        if (auto* p = bridge_.playback()) p->seek(std::uint64_t(position_->value()));
    });
    connect(loop_, &QCheckBox::toggled, this, [this](bool on) {
        if (auto* p = bridge_.playback()) p->setLoop(on);
    });
    connect(speed_, qOverload<int>(&QComboBox::currentIndexChanged), this,
            [this](int index) { setSpeed(Speed(index)); });
    refresh();
}

void TransportBar::setSpeed(Speed speed) {
    if (speed_->currentIndex() != int(speed)) speed_->setCurrentIndex(int(speed));
    auto* playback = bridge_.playback();
    if (!playback) return;
    playback->setSpeed(speed == Speed::RealTime ? 1.0 : speed == Speed::Double ? 2.0 : 0.0);
    bridge_.setLockstep(speed == Speed::EveryFrame);
}

void TransportBar::togglePause() {
    auto* playback = bridge_.playback();
    if (!playback) return;
    playback->setPaused(!playback->paused());
    refresh();
}

void TransportBar::refresh() {
    auto* playback = bridge_.playback();
    setVisible(playback != nullptr);
    if (!playback) return;
    const core::SourceInfo info = bridge_.sourceInfo();
    const bool paused = playback->paused();
    playPause_->setText(paused ? tr("Play") : tr("Pause"));
    step_->setEnabled(paused);
    const int last = info.frameCount > 0 ? int(info.frameCount) - 1 : 0;
    position_->setRange(0, last);
    // The frame shown is the one before the next; the slider follows unless dragged.
    const int shown = info.position > 0 ? int(info.position) - 1 : 0;
    if (!position_->isSliderDown()) position_->setValue(shown);
    label_->setText(info.rateHz > 0 ? tr("frame %1 / %2 at %3 Hz")
                                          .arg(shown + 1)
                                          .arg(info.frameCount)
                                          .arg(info.rateHz, 0, 'f', 1)
                                    : tr("frame %1 / %2").arg(shown + 1).arg(info.frameCount));
}

}  // namespace lasergrasp::ui
