#pragma once

#include <QWidget>

class QCheckBox;
class QComboBox;
class QLabel;
class QPushButton;
class QSlider;

namespace lasergrasp::ui {

class WorkerBridge;

/// The transport controls of a recording: play/pause, step, a position slider that seeks,
/// loop, and the speed (real time, twice, or every frame as fast as the pipeline takes it).
/// Hidden while the source is a camera or the simulation.
class TransportBar : public QWidget {
    Q_OBJECT
public:
    /// The speeds of the speed box, in its order.
    enum class Speed { RealTime, Double, EveryFrame };

    explicit TransportBar(WorkerBridge& bridge, QWidget* parent = nullptr);

    /// Shows the source's position and state; hides the bar for a live source. Called by the
    /// window's status timer and when the source changes.
    void refresh();
    void setSpeed(Speed speed);

    QPushButton* playPauseButton() const { return playPause_; }
    QPushButton* stepButton() const { return step_; }
    QSlider* positionSlider() const { return position_; }
    QLabel* positionLabel() const { return label_; }
    QCheckBox* loopBox() const { return loop_; }
    QComboBox* speedBox() const { return speed_; }

private:
    void togglePause();

    WorkerBridge& bridge_;
    QPushButton* playPause_;
    QPushButton* step_;
    QSlider* position_;
    QLabel* label_;
    QCheckBox* loop_;
    QComboBox* speed_;
};

}  // namespace lasergrasp::ui
