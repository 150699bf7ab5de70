#pragma once

#include <memory>

#include <QLabel>
#include <QTableWidget>
#include <QWidget>

#include "runtime/FrameResult.h"

class QFormLayout;

namespace lasergrasp::ui {

/// The pose stage inspector: for the newest pose result, the VFH chi-square distance to every
/// template (the best one highlighted), the coarse margin, the chosen library and each
/// library's nearest distance, keypoint and correspondence counts, the fit (inlier RMSE, inlier
/// ratio, confidence), the method, the time of each stage and the status, so that the user can
/// see why a match failed. Says what to do when there is no pose.
class PosePanel : public QWidget {
    Q_OBJECT
public:
    /// Shown while there is no pose result.
    static const char* const kNoPose;

    /// With `hideTimes`, stage times show as a dash (reproducible screenshots).
    explicit PosePanel(bool hideTimes = false, QWidget* parent = nullptr);

    /// Shows the pose of `result`; a result without one shows kNoPose.
    void setResult(const core::FrameResultPtr& result);

    /// The text under the fields (kNoPose, or the estimate's status).
    QLabel* messageLabel() const { return message_; }
    /// One row per template: template number and chi-square distance.
    QTableWidget* templateDistances() const { return templates_; }
    /// One row per loaded library: name and nearest VFH distance.
    QTableWidget* libraryDistances() const { return libraries_; }
    /// One row per stage: name and milliseconds.
    QTableWidget* stageTimes() const { return timings_; }
    /// The value shown for a field ("Library", "Method", "Inlier RMSE", ...); empty if unknown.
    QString field(const QString& name) const;
    /// The row of templateDistances() shown as the best match, or -1.
    int highlightedTemplate() const { return highlighted_; }

private:
    void addField(const QString& name);
    void setField(const QString& name, const QString& value);
    void showPose(const core::PoseResult& pose);
    QString milliseconds(double ms) const;

    bool hideTimes_;
    std::shared_ptr<const core::PoseResult> shown_;
    QWidget* details_;
    QFormLayout* fields_;
    QLabel* message_;
    QTableWidget* templates_;
    QTableWidget* libraries_;
    QTableWidget* timings_;
    int highlighted_ = -1;
};

}  // namespace lasergrasp::ui
