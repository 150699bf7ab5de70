#include "ui/MainWindow.h"

#include <cstdio>

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDateTime>
#include <QDockWidget>
#include <QFileDialog>
#include <QMenuBar>
#include <QMessageBox>
#include <QPainter>
#include <QScrollArea>
#include <QSettings>
#include <QSplitter>
#include <QStandardPaths>
#include <QStatusBar>
#include <QVBoxLayout>

#include "io/OpenSource.h"
#include "lasergrasp/Version.h"
#include "params/InputLimitParameters.h"
#include "ui/CloudView.h"
#include "ui/DetectionOverlay.h"
#include "ui/GraspPanel.h"
#include "ui/ImageView.h"
#include "ui/LaserLabelDialog.h"
#include "ui/LogPanel.h"
#include "ui/ParameterPanel.h"
#include "ui/PosePanel.h"
#include "ui/TemplatePanel.h"
#include "ui/TransportBar.h"

namespace lasergrasp::ui {

namespace {
constexpr int kStatusIntervalMs = 250;
const QSize kDefaultSize(1280, 800);
const QString kDash = QStringLiteral("\u2013");  ///< shown for values hidden in screenshots
const char* const kShowPreprocessedKey = "view/showPreprocessed";
const char* const kShowFilteredCloudKey = "view/showFilteredCloud";
const char* const kShowArmKey = "view/showArm";

/// A checkable menu action with a Ctrl shortcut and a status tip.
QAction* addToggle(QMenu* menu, const QString& text, const char* name, Qt::Key key,
                   const QString& tip) {
    QAction* action = menu->addAction(text);
    action->setObjectName(name);
    action->setCheckable(true);
    action->setShortcut(QKeySequence(Qt::CTRL | key));
    action->setStatusTip(tip);
    return action;
}

}  // namespace

MainWindow::MainWindow(WorkerBridge& bridge, const core::ParameterSet& params,
                       MainWindowOptions options, QWidget* parent)
    : QMainWindow(parent),
      bridge_(bridge),
      options_(options),
      splitter_(new QSplitter(Qt::Horizontal, this)),
      imageView_(new ImageView),
      cloudView_(new CloudView),
      templatePanel_(new TemplatePanel(&bridge, options_.turntables)),
      graspPanel_(new GraspPanel(&bridge)),
      parameterPanel_(new ParameterPanel),
      posePanel_(new PosePanel(options_.screenshotMode)),
      logPanel_(new LogPanel),
      resultStatus_(new QLabel),
      sourceLabel_(new QLabel),
      fpsLabel_(new QLabel),
      droppedLabel_(new QLabel),
      processedLabel_(new QLabel),
      transport_(new TransportBar(bridge)),
      recordingLabel_(new QLabel) {
    setWindowTitle(QStringLiteral("LaserGrasp %1 \u2014 %2").arg(kVersion, bridge_.sourceName()));
    setDockOptions(AnimatedDocks | AllowTabbedDocks);

    imageView_->setObjectName("imageView");
    cloudView_->setObjectName("cloudView");
    splitter_->setObjectName("views");
    splitter_->addWidget(imageView_);
    splitter_->addWidget(cloudView_);
    splitter_->setChildrenCollapsible(false);
    splitter_->setHandleWidth(6);
    // The transport bar sits under the views and takes no room while hidden (live sources).
    auto* central = new QWidget;
    auto* centralLayout = new QVBoxLayout(central);
    centralLayout->setContentsMargins(0, 0, 0, 0);
    centralLayout->setSpacing(0);
    centralLayout->addWidget(splitter_, 1);
    centralLayout->addWidget(transport_);
    setCentralWidget(central);
    if (bridge_.lockstep()) transport_->setSpeed(TransportBar::Speed::EveryFrame);

    // The right column runs the full height; the log sits under the two views only.
    setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);
    QDockWidget* templates =
        addPanel(tr("Templates"), "templatesDock", templatePanel_, Qt::RightDockWidgetArea);
    QDockWidget* grasp = addPanel(tr("Grasp"), "graspDock", graspPanel_, Qt::RightDockWidgetArea);
    // Templates are captured once per object, grasps taught and executed on every use: the
    // grasp panel in front, both tall enough for their controls.
    tabifyDockWidget(templates, grasp);
    grasp->raise();
    QDockWidget* parameters =
        addPanel(tr("Parameters"), "parametersDock", parameterPanel_, Qt::RightDockWidgetArea);
    // The inspector is for finding out why a match failed: a tab behind the parameters, which
    // are wanted more often, scrolling as a whole as its tables grow with the templates.
    auto* poseScroll = new QScrollArea;
    poseScroll->setWidgetResizable(true);
    poseScroll->setWidget(posePanel_);
    QDockWidget* pose = addPanel(tr("Pose"), "poseDock", poseScroll, Qt::RightDockWidgetArea);
    tabifyDockWidget(parameters, pose);
    parameters->raise();
    QDockWidget* logDock = addPanel(tr("Log"), "logDock", logPanel_, Qt::BottomDockWidgetArea);
    parameterPanel_->setMinimumWidth(300);
    logPanel_->setMinimumHeight(90);
    createMenus();

    recordingLabel_->setObjectName("recordingLabel");
    recordingLabel_->setStyleSheet("color: #c00000; font-weight: bold");
    recordingLabel_->hide();
    for (QLabel* label :
         {recordingLabel_, sourceLabel_, fpsLabel_, droppedLabel_, processedLabel_}) {
        label->setContentsMargins(8, 0, 8, 0);
        statusBar()->addPermanentWidget(label);
    }
    statusBar()->addWidget(resultStatus_, 1);
    resultStatus_->setObjectName("resultStatus");
    fpsLabel_->setToolTip(tr("Pipeline results per second over the last second"));
    droppedLabel_->setToolTip(
        tr("Frames replaced by a newer one before the pipeline could take them"));
    processedLabel_->setToolTip(tr("Frames the pipeline has run on"));

    resize(kDefaultSize);
    // Shares of the default 1280 x 800 layout; restoreLayout() replaces them with the user's.
    resizeDocks({parameters}, {340}, Qt::Horizontal);
    resizeDocks({grasp, parameters}, {330, 445}, Qt::Vertical);
    resizeDocks({logDock}, {150}, Qt::Vertical);
    splitter_->setSizes({1, 1});
    if (!options_.screenshotMode) restoreLayout();

    logPanel_->setTimestampsShown(!options_.screenshotMode);
    core::setInputLimits(core::inputLimitsFrom(params));
    parameterPanel_->setParameters(params);  // before connecting: the worker has them already
    cloudView_->setParameters(params);
    templatePanel_->setParameters(params);
    connect(parameterPanel_, &ParameterPanel::parametersChanged, &bridge_,
            &WorkerBridge::setParameters);
    // After the bridge's own slot: the template panel's library list then follows the
    // pipeline's reload of a new pose.library_dir.
    connect(parameterPanel_, &ParameterPanel::parametersChanged, this,
            [this](const core::ParameterSet& changed) {
                core::setInputLimits(core::inputLimitsFrom(changed));
                cloudView_->setParameters(changed);
                templatePanel_->setParameters(changed);
            });
    connect(parameterPanel_, &ParameterPanel::logMessage, this, &MainWindow::log);
    connect(templatePanel_, &TemplatePanel::logMessage, this, &MainWindow::log);
    connect(graspPanel_, &GraspPanel::logMessage, this, &MainWindow::log);
    connect(cloudView_, &CloudView::logMessage, this, &MainWindow::log);
    connect(&bridge_, &WorkerBridge::resultReady, this, &MainWindow::showResult);
    connect(&bridge_, &WorkerBridge::message, this, &MainWindow::workerMessage);
    connect(&bridge_, &WorkerBridge::frameFailed, this,
            [this](const QString& error) { log(core::MessageLevel::Error, error); });
    if (!options_.screenshotMode) {
        // In screenshots the pointer of the X server may sit anywhere over the window.
        connect(imageView_, &ImageView::imagePointHovered, &bridge_, &WorkerBridge::aimLaserAt);
    }

    statusTimer_.setInterval(kStatusIntervalMs);
    connect(&statusTimer_, &QTimer::timeout, this, &MainWindow::updateStatus);
    statusTimer_.start();
    updateStatus();
}

MainWindow::~MainWindow() = default;

QDockWidget* MainWindow::addPanel(const QString& title, const QString& name, QWidget* panel,
                                  Qt::DockWidgetArea area) {
    auto* dock = new QDockWidget(title, this);
    dock->setObjectName(name);  // saveState() needs a name per dock
    panel->setParent(dock);
    dock->setWidget(panel);
    addDockWidget(area, dock);
    return dock;
}

void MainWindow::createMenus() {
    QMenu* file = menuBar()->addMenu(tr("&File"));
    QAction* openFile =
        file->addAction(tr("&Open recording file..."), this, [this] { chooseRecording(false); });
    openFile->setShortcut(QKeySequence::Open);
    openFile->setStatusTip(tr("Play a video, a ROS bag or an OpenNI .oni file"));
    file->addAction(tr("Open recording &folder..."), this, [this] { chooseRecording(true); })
        ->setStatusTip(tr("Play a TUM RGB-D folder, a folder of PCD files or of images"));
    record_ = file->addAction(tr("&Record"));
    record_->setObjectName("record");
    record_->setCheckable(true);
    record_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_R));
    record_->setStatusTip(tr("Record every frame of the source into a new TUM folder"));
    connect(record_, &QAction::toggled, this, &MainWindow::setRecording);
    file->addSeparator();
    QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
    quit->setShortcut(QKeySequence::Quit);

    QMenu* view = menuBar()->addMenu(tr("&View"));
    showPreprocessed_ =
        addToggle(view, tr("Show &pre-processed image"), "showPreprocessed", Qt::Key_P,
                  tr("Show the image the detectors see (median filter, "
                     "saturation boost) instead of the camera's"));
    connect(showPreprocessed_, &QAction::toggled, this, [this] {
        if (shown_.result) showImage(shown_);
    });
    showFilteredCloud_ = addToggle(view, tr("&Filtered cloud"), "showFilteredCloud", Qt::Key_F,
                                   tr("Show the cloud the table plane is fit to (pass-through, "
                                      "voxel grid) instead of the camera's"));
    connect(showFilteredCloud_, &QAction::toggled, cloudView_, &CloudView::setShowFiltered);
    showArm_ = addToggle(view, tr("Show &arm"), "showArm", Qt::Key_M,
                         tr("Draw the arm at its joints in the 3D view (the planned gripper is "
                            "drawn either way)"));
    showArm_->setChecked(cloudView_->showsArm());
    connect(showArm_, &QAction::toggled, cloudView_, &CloudView::setShowArm);
    view->addAction(tr("Reset 3D view"), cloudView_, &CloudView::resetCamera);
    view->addSeparator();
    for (QDockWidget* dock : findChildren<QDockWidget*>()) {
        view->addAction(dock->toggleViewAction());
    }

    QMenu* tools = menuBar()->addMenu(tr("&Tools"));
    tools->addAction(tr("&Label laser in a recording file..."), this,
                     [this] { labelRecording(false); });
    tools
        ->addAction(tr("Label laser in a recording f&older..."), this,
                    [this] { labelRecording(true); })
        ->setStatusTip(tr("Click the dot frame by frame and save labels.csv for eval-detection"));

    QMenu* help = menuBar()->addMenu(tr("&Help"));
    help->addAction(tr("&About LaserGrasp"), this, [this] {
        QMessageBox::about(this, tr("About LaserGrasp"),
                           tr("<b>LaserGrasp %1</b><p>%2</p>").arg(kVersion, kDescription));
    });
}

namespace {

/// A recording the user picks: a folder or a file; empty when cancelled.
QString askForRecording(QWidget* parent, bool folder) {
    return folder ? QFileDialog::getExistingDirectory(parent, QObject::tr("Open recording folder"))
                  : QFileDialog::getOpenFileName(
                        parent, QObject::tr("Open recording file"), QString(),
                        QObject::tr("Recordings (*.avi *.mp4 *.mkv *.webm *.mov *.bag *.oni);;"
                                    "All files (*)"));
}

}  // namespace

void MainWindow::chooseRecording(bool folder) {
    const QString path = askForRecording(this, folder);
    if (path.isEmpty()) return;
    openRecording(QString::fromStdString(core::sourceUriForPath(path.toStdString())));
}

void MainWindow::openRecording(const QString& uri) {
    if (!options_.openSession) return;  // the actions are disabled
    try {
        Session session = options_.openSession(uri.toStdString(), parameterPanel_->parameters());
        bridge_.replaceSession(std::move(session.source), std::move(session.processor));
        sourceReplaced(std::move(session.turntables));
    } catch (const std::exception& e) {
        log(core::MessageLevel::Error,
            tr("Cannot open %1: %2; keeping %3").arg(uri, e.what(), bridge_.sourceName()));
    }
}

void MainWindow::labelRecording(bool folder) {
    const QString path = askForRecording(this, folder);
    if (path.isEmpty()) return;
    const QString labels = folder ? path + "/labels.csv" : path + ".labels.csv";
    try {
        auto recording = core::openSource(
            core::SourceUri::parse(core::sourceUriForPath(path.toStdString())), {});
        auto* dialog =
            new LaserLabelDialog(std::move(recording), parameterPanel_->parameters(), labels, this);
        dialog->setAttribute(Qt::WA_DeleteOnClose);
        dialog->show();
    } catch (const std::exception& e) {
        log(core::MessageLevel::Error, tr("Cannot label %1: %2").arg(path, e.what()));
    }
}

void MainWindow::setRecording(bool on) {
    if (!on) {
        if (const auto stats = bridge_.stopRecording()) {
            log(stats->error.empty() ? core::MessageLevel::Info : core::MessageLevel::Warning,
                tr("Recording stopped: %1 frames, %2 dropped%3")
                    .arg(stats->frames)
                    .arg(stats->dropped)
                    .arg(stats->error.empty() ? QString()
                                              : "; " + QString::fromStdString(stats->error)));
        }
        return;
    }
    const QString base = recordingsDir_.isEmpty()
                             ? QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation) +
                                   "/LaserGrasp recordings"
                             : recordingsDir_;
    const QString folder =
        base + "/recording-" + QDateTime::currentDateTime().toString("yyyyMMdd-HHmmss");
    try {
        bridge_.startRecording(folder.toStdString(), parameterPanel_->parameters().toJson());
        recordingTime_.start();
        log(core::MessageLevel::Info, tr("Recording into %1").arg(folder));
    } catch (const std::exception& e) {
        log(core::MessageLevel::Error, tr("Cannot record: %1").arg(e.what()));
        const QSignalBlocker block(record_);
        record_->setChecked(false);
    }
}

void MainWindow::sourceReplaced(TurntableFactory turntables) {
    {
        const QSignalBlocker block(record_);
        record_->setChecked(false);  // the bridge stopped the recording with the old source
    }
    setWindowTitle(QStringLiteral("LaserGrasp %1 \u2014 %2").arg(kVersion, bridge_.sourceName()));
    templatePanel_->setTurntables(std::move(turntables));
    transport_->setSpeed(TransportBar::Speed(transport_->speedBox()->currentIndex()));
    sourceProblem_.clear();
    log(core::MessageLevel::Info, tr("Source: %1").arg(bridge_.sourceName()));
    updateStatus();
}

QImage MainWindow::grabWindow() {
    if (options_.screenshotMode && focusWidget()) {
        focusWidget()->clearFocus();  // a text cursor blinks: with it no two screenshots match
    }
    updateStatus();  // the status bar's timer may not have seen the newest state yet
    // Labels whose text just changed have asked for a new layout; grab() would not wait for it.
    QCoreApplication::sendPostedEvents(nullptr, QEvent::LayoutRequest);
    QImage image = grab().toImage();
    // QWidget::grab() leaves QOpenGLWidgets blank under some platforms; the 3D view's own
    // framebuffer is the reliable copy, so it is drawn over its place.
    QPainter painter(&image);
    painter.drawImage(cloudView_->mapTo(this, QPoint(0, 0)), cloudView_->grabFramebuffer());
    painter.end();
    return image;
}

void MainWindow::log(core::MessageLevel level, const QString& text) {
    logPanel_->append(level, text);
    if (level != core::MessageLevel::Info) {
        std::fprintf(stderr, "lasergrasp: %s: %s\n", LogPanel::levelName(level), qPrintable(text));
    }
}

void MainWindow::closeEvent(QCloseEvent* event) {
    if (!options_.screenshotMode) saveLayout();
    bridge_.stop();  // no result may arrive for widgets that are about to go
    statusTimer_.stop();
    event->accept();
}

void MainWindow::showResult(const DisplayResult& display) {
    const core::FrameResult& result = *display.result;
    // A frame a stage threw on has no detections, cloud or pose: the views and panels keep the
    // newest good result (what the user acts on; it may have been coalesced away behind the
    // failed one), and the error is said in the status bar, over the image and in the log
    // (frameFailed).
    const DisplayResult& good = result.ok() ? display : bridge_.latestGood();
    if (good.result && good.result != shown_.result) {
        shown_ = good;
        showImage(good);
        cloudView_->setResult(good.result);
        templatePanel_->setResult(good.result);
        graspPanel_->setResult(good.result);
        posePanel_->setResult(good.result);
    }

    const QString error = QString::fromStdString(result.error);
    resultStatus_->setText(result.ok() ? QString::fromStdString(result.status) : error);
    // The lock is what the user is after: blue like its frame while it holds. Set on change
    // only, since a style sheet re-polishes the label.
    const QString style =
        result.lock.locked
            ? QStringLiteral("color: %1; font-weight: bold").arg(DetectionOverlay::kLocked.name())
            : QString();
    if (resultStatus_->styleSheet() != style) resultStatus_->setStyleSheet(style);
    lastResultError_ = error;
    updateImageMessage();
}

void MainWindow::showImage(const DisplayResult& display) {
    const core::FrameResult& result = *display.result;
    const bool wantPreprocessed = showPreprocessed_->isChecked();
    const bool preprocessed = wantPreprocessed && !display.preprocessed.isNull();
    const QImage& image = preprocessed ? display.preprocessed : display.image;
    if (!image.isNull()) imageView_->setImage(image);
    imageView_->setDetections(result.detections, result.lock);

    const std::uint64_t sequence = result.frame ? result.frame->sequence : 0;
    QString frameLine = tr("frame %1").arg(sequence);
    if (preprocessed) {
        frameLine += tr(", pre-processed");
    } else if (wantPreprocessed) {
        frameLine += tr(", raw (no pre-processed image)");
    }
    QStringList lines{frameLine};
    if (options_.screenshotMode) {
        lines << tr("FPS %1  latency %1 ms (hidden in screenshots)").arg(kDash);
    } else {
        lines << tr("FPS %1  latency %2 ms")
                     .arg(bridge_.stats().fps, 0, 'f', 1)
                     .arg(result.latencyMs, 0, 'f', 1);
    }
    if (!result.detections.status.empty()) {
        lines << tr("objects: %1").arg(QString::fromStdString(result.detections.status));
    }
    imageView_->setOverlayLines(lines);
}

void MainWindow::workerMessage(core::MessageLevel level, const QString& text) {
    log(level, text);
    if (level != core::MessageLevel::Info) sourceProblem_ = text;
    updateImageMessage();
}

void MainWindow::updateImageMessage() {
    const BridgeStats stats = bridge_.stats();
    QString message;
    if (!lastResultError_.isEmpty()) {
        message = tr("Pipeline error: %1").arg(lastResultError_);
    } else if (stats.sourceEnded && !sourceProblem_.isEmpty()) {
        message = sourceProblem_;
    } else if (imageView_->image().isNull()) {
        message = stats.sourceEnded
                      ? tr("The source ended before delivering a frame")
                      : tr("Waiting for the camera (%1)...").arg(bridge_.sourceName());
    }
    imageView_->setMessage(message);
}

void MainWindow::updateStatus() {
    const BridgeStats stats = bridge_.stats();
    sourceLabel_->setText(stats.sourceEnded ? tr("Source: %1 (ended)").arg(bridge_.sourceName())
                                            : tr("Source: %1").arg(bridge_.sourceName()));
    if (options_.screenshotMode) {
        fpsLabel_->setText(tr("FPS %1").arg(kDash));
        droppedLabel_->setText(tr("Dropped %1").arg(kDash));
        processedLabel_->setText(tr("Processed %1").arg(kDash));
    } else {
        fpsLabel_->setText(tr("FPS %1").arg(stats.fps, 0, 'f', 1));
        droppedLabel_->setText(tr("Dropped %1").arg(stats.worker.dropped));
        processedLabel_->setText(tr("Processed %1").arg(stats.worker.processed));
    }
    transport_->refresh();
    const auto recording = bridge_.recordingStats();
    recordingLabel_->setVisible(recording.has_value());
    if (recording) {
        const qint64 seconds = recordingTime_.isValid() ? recordingTime_.elapsed() / 1000 : 0;
        recordingLabel_->setText(tr("REC %1:%2, %3 frames, %4 dropped")
                                     .arg(seconds / 60)
                                     .arg(seconds % 60, 2, 10, QChar('0'))
                                     .arg(recording->frames)
                                     .arg(recording->dropped));
    }
    updateImageMessage();  // the source may have ended since the last result
}

void MainWindow::restoreLayout() {
    const QSettings settings(kOrganization, kApplication);
    restoreGeometry(settings.value("window/geometry").toByteArray());
    restoreState(settings.value("window/state").toByteArray());
    splitter_->restoreState(settings.value("window/splitter").toByteArray());
    showPreprocessed_->setChecked(settings.value(kShowPreprocessedKey, false).toBool());
    showFilteredCloud_->setChecked(settings.value(kShowFilteredCloudKey, false).toBool());
    showArm_->setChecked(settings.value(kShowArmKey, true).toBool());
}

void MainWindow::saveLayout() const {
    QSettings settings(kOrganization, kApplication);
    settings.setValue("window/geometry", saveGeometry());
    settings.setValue("window/state", saveState());
    settings.setValue("window/splitter", splitter_->saveState());
    settings.setValue(kShowPreprocessedKey, showPreprocessed_->isChecked());
    settings.setValue(kShowFilteredCloudKey, showFilteredCloud_->isChecked());
    settings.setValue(kShowArmKey, showArm_->isChecked());
}

}  // namespace lasergrasp::ui
