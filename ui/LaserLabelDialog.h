#pragma once

#include <map>
#include <memory>

#include <QDialog>

#include "io/LaserLabels.h"
#include "params/ParameterTable.h"
#include "sensor/FrameSource.h"

class QLabel;
class QPushButton;

namespace lasergrasp::core {
class Pipeline;
}

namespace lasergrasp::ui {

class ImageView;

/// Tools > Label laser: steps through a recording frame by frame; a click on the image puts
/// the dot there, "No dot" says there is none, Save writes labels.csv (the format
/// eval-detection --labels reads). A frame not yet labelled is prefilled with the pipeline's
/// detection, run in sequence as live, so that a person only corrects it. Labels already in
/// the file are loaded and kept.
class LaserLabelDialog : public QDialog {
    Q_OBJECT
public:
    /// `recording` must be a recording (it has playback()); throws std::invalid_argument when
    /// it is not. A labels file that exists but cannot be read is reported in the dialog.
    LaserLabelDialog(std::unique_ptr<core::FrameSource> recording, const core::ParameterSet& params,
                     const QString& labelsPath, QWidget* parent = nullptr);
    ~LaserLabelDialog() override;

    /// Shows frame `index` (clamped), prefilling its label from the detector if it has none.
    void showFrame(std::uint64_t index);
    /// Marks the dot of the shown frame at `pixel`.
    void markDot(const QPointF& pixel);
    /// Says the shown frame has no dot.
    void markNoDot();
    /// Writes the labels; false (and the reason in the dialog) when it cannot.
    bool save();

    const std::map<std::uint64_t, core::LaserLabel>& labels() const { return labels_; }
    std::uint64_t currentFrame() const { return current_; }
    QLabel* statusLabel() const { return status_; }
    ImageView* imageView() const { return view_; }

private:
    void showLabel();

    std::unique_ptr<core::FrameSource> recording_;
    std::unique_ptr<core::Pipeline> pipeline_;
    QString labelsPath_;
    std::map<std::uint64_t, core::LaserLabel> labels_;
    std::map<std::uint64_t, bool> fromDetector_;  ///< labels a person has not confirmed
    std::uint64_t current_ = 0;
    std::uint64_t frameCount_ = 0;
    ImageView* view_;
    QLabel* status_;
    QPushButton* previous_;
    QPushButton* next_;
};

}  // namespace lasergrasp::ui
