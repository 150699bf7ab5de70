#pragma once

#include <QAction>
#include <QElapsedTimer>
#include <QImage>
#include <QLabel>
#include <QMainWindow>
#include <QTimer>

#include <functional>
#include <memory>
#include <string>

#include "params/ParameterTable.h"
#include "ui/DisplayResult.h"
#include "ui/TemplatePanel.h"
#include "ui/WorkerBridge.h"

class QDockWidget;
class QSplitter;

namespace lasergrasp::ui {

class CloudView;
class GraspPanel;
class ImageView;
class LogPanel;
class ParameterPanel;
class PosePanel;
class TransportBar;

/// A session File > Open recording starts: the source, the pipeline for it, its turntables.
struct Session {
    std::unique_ptr<core::FrameSource> source;
    std::unique_ptr<core::FrameProcessor> processor;
    TurntableFactory turntables;
};
/// Opens the recording `uri` as a session with these parameters; throws with the reason.
using SessionOpener = std::function<Session(const std::string& uri, const core::ParameterSet&)>;

/// How the main window behaves.
struct MainWindowOptions {
    /// Reproducible screenshots: QSettings are neither read nor written, run-dependent text
    /// (rates, latencies, drop counts, timestamps) is hidden, the mouse does not aim the laser.
    bool screenshotMode = false;
    /// Turntables for template capture; without one capture stays disabled and says why.
    TurntableFactory turntables = {};
    /// How File > Open recording opens one; without it those actions are disabled.
    SessionOpener openSession = {};
};

/// The application window: live image with detections and lock (left) and 3D cloud (right) in a
/// splitter, docks for templates, grasp, parameters, the pose inspector and the log, and a status
/// bar with the lock status, source, rate and frame counters. Window geometry, dock layout and the
/// choice of raw or pre-processed image persist in QSettings.
class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    static constexpr const char* kOrganization = "LaserGrasp";
    static constexpr const char* kApplication = "lasergrasp";

    /// Shows `bridge`'s results; `params` are the values the session started with. The bridge
    /// must outlive the window.
    MainWindow(WorkerBridge& bridge, const core::ParameterSet& params,
               MainWindowOptions options = {}, QWidget* parent = nullptr);
    ~MainWindow() override;

    /// An image of the whole window as on screen, the 3D view included.
    QImage grabWindow();
    /// Adds a message of the window's own to the log (and to stderr for warnings and errors).
    void log(core::MessageLevel level, const QString& text);

    /// View > "Show pre-processed image": the image view shows the detectors' input instead of
    /// the camera's image. Persists in QSettings (not in screenshot mode).
    QAction* showPreprocessedAction() const { return showPreprocessed_; }
    /// View > "Filtered cloud": the 3D view shows the cloud the table plane was fit to
    /// (pass-through and voxel grid) instead of the camera's. Persists like the one above.
    QAction* showFilteredCloudAction() const { return showFilteredCloud_; }
    /// View > "Show arm": the 3D view draws the arm (the planned gripper is drawn either way).
    /// On by default; persists like the ones above.
    QAction* showArmAction() const { return showArm_; }
    /// File > Record: records every frame of the source into a new folder of the recordings
    /// folder (Documents/LaserGrasp recordings unless set).
    QAction* recordAction() const { return record_; }
    void setRecordingsDir(const QString& folder) { recordingsDir_ = folder; }
    /// The transport controls (shown while the source is a recording).
    TransportBar* transportBar() const { return transport_; }
    /// Moves the session to the recording `uri` (File > Open recording); when it cannot be
    /// opened, the log says why and the current source goes on.
    void openRecording(const QString& uri);
    ImageView* imageView() const { return imageView_; }
    CloudView* cloudView() const { return cloudView_; }
    ParameterPanel* parameterPanel() const { return parameterPanel_; }
    TemplatePanel* templatePanel() const { return templatePanel_; }
    GraspPanel* graspPanel() const { return graspPanel_; }
    PosePanel* posePanel() const { return posePanel_; }
    LogPanel* logPanel() const { return logPanel_; }

protected:
    void closeEvent(QCloseEvent* event) override;

private:
    QDockWidget* addPanel(const QString& title, const QString& name, QWidget* panel,
                          Qt::DockWidgetArea area);
    void createMenus();
    void chooseRecording(bool folder);
    void labelRecording(bool folder);
    /// Says that the bridge now runs a new source: title, transport, template capture.
    void sourceReplaced(TurntableFactory turntables);
    void setRecording(bool on);
    void showResult(const DisplayResult& display);
    /// The image, detections and overlay text of `display` in the image view.
    void showImage(const DisplayResult& display);
    void workerMessage(core::MessageLevel level, const QString& text);
    void updateStatus();
    void updateImageMessage();
    void restoreLayout();
    void saveLayout() const;

    WorkerBridge& bridge_;
    MainWindowOptions options_;
    QSplitter* splitter_;
    ImageView* imageView_;
    CloudView* cloudView_;
    TemplatePanel* templatePanel_;
    GraspPanel* graspPanel_;
    ParameterPanel* parameterPanel_;
    PosePanel* posePanel_;
    LogPanel* logPanel_;
    QAction* showPreprocessed_ = nullptr;
    QAction* showFilteredCloud_ = nullptr;
    QAction* showArm_ = nullptr;
    QAction* record_ = nullptr;
    QLabel* resultStatus_;
    QLabel* sourceLabel_;
    QLabel* fpsLabel_;
    QLabel* droppedLabel_;
    QLabel* processedLabel_;
    TransportBar* transport_;
    QLabel* recordingLabel_;
    QString recordingsDir_;  ///< empty: Documents/LaserGrasp recordings
    QElapsedTimer recordingTime_;
    QTimer statusTimer_;
    QString sourceProblem_;  ///< the worker's last warning or error, shown once the source ended
    QString lastResultError_;
    DisplayResult shown_;  ///< the last good result, which the views show
};

}  // namespace lasergrasp::ui
