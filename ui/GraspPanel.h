#pragma once

#include <QPushButton>
#include <QWidget>

namespace lasergrasp::ui {

/// Grasp controls. "Execute grasp" stays disabled until grasp planning and the arm exist
/// (issue 6); "Stop" is disabled while the arm is not moving. Tooltips say why.
class GraspPanel : public QWidget {
    Q_OBJECT
public:
    /// Why execution is disabled; shown as the button's tooltip and under it.
    static const char* const kExecuteUnavailable;
    /// Why Stop is disabled.
    static const char* const kStopUnavailable;

    explicit GraspPanel(QWidget* parent = nullptr);

    QPushButton* executeButton() const { return execute_; }
    QPushButton* stopButton() const { return stop_; }

private:
    QPushButton* execute_;
    QPushButton* stop_;
};

}  // namespace lasergrasp::ui
