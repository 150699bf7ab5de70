#pragma once

#include <QWidget>

#include "pose/GuidedCapture.h"

namespace lasergrasp::ui {

/// The guided capture seen from above: a ring with a tick at each of the k target turns, a dot
/// with its number on each view taken (at its measured turn), a needle where the object stands
/// now, and the hint ("turn about 25° more") beneath. Turns are anticlockwise from the top, as
/// a caregiver looking down at the table turns them.
class CaptureRing : public QWidget {
    Q_OBJECT
public:
    explicit CaptureRing(QWidget* parent = nullptr);

    /// Shows the capture's newest state.
    void setState(const core::GuidedCaptureState& state);
    const core::GuidedCaptureState& state() const { return state_; }

    QSize sizeHint() const override;

protected:
    void paintEvent(QPaintEvent* event) override;

private:
    core::GuidedCaptureState state_;
};

}  // namespace lasergrasp::ui
