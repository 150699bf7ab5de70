#include "ui/TemplatePanel.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <QHBoxLayout>
#include <QPainter>
#include <QPointer>
#include <QVBoxLayout>

#include "common/Paths.h"
#include "ui/CaptureRing.h"
#include "ui/HintLabel.h"
#include "ui/WorkerBridge.h"

namespace lasergrasp::ui {

const char* const TemplatePanel::kNeedsLock = "Lock an object with the laser first";
const char* const TemplatePanel::kNeedsDepth =
    "Template capture needs depth, and this source gives colour only";

namespace {

constexpr int kThumbnailMarginPx = 4;  ///< image pixels kept around the object's crop

/// The object's crop of the frame's colour image: the box of the view's points projected into
/// the image. Null when no point projects into it.
QImage thumbnailOf(const core::Frame& frame, const core::CloudXYZRGB& cloud) {
    const core::CameraIntrinsics& k = frame.intrinsics;
    double minU = std::numeric_limits<double>::infinity(), minV = minU;
    double maxU = -minU, maxV = -minU;
    for (const auto& p : cloud.points) {
        const Eigen::Vector3d point = p.getVector3fMap().cast<double>();
        if (!point.allFinite() || !(point.z() > 0.0)) continue;
        const Eigen::Vector2d uv = k.project(point);
        minU = std::min(minU, uv.x());
        minV = std::min(minV, uv.y());
        maxU = std::max(maxU, uv.x());
        maxV = std::max(maxV, uv.y());
    }
    if (!(minU <= maxU)) return {};
    const cv::Rect box = cv::Rect(cv::Point(int(std::floor(minU)) - kThumbnailMarginPx,
                                            int(std::floor(minV)) - kThumbnailMarginPx),
                                  cv::Point(int(std::ceil(maxU)) + kThumbnailMarginPx + 1,
                                            int(std::ceil(maxV)) + kThumbnailMarginPx + 1)) &
                         cv::Rect(0, 0, frame.color.cols, frame.color.rows);
    if (box.empty()) return {};
    return WorkerBridge::toQImage(frame.color(box).clone())
        .scaled(TemplatePanel::kThumbnailSize, TemplatePanel::kThumbnailSize, Qt::KeepAspectRatio,
                Qt::SmoothTransformation);
}

/// The icon of a view not captured (yet): a grey square, so that the strip keeps its layout.
QImage placeholder() {
    QImage image(TemplatePanel::kThumbnailSize, TemplatePanel::kThumbnailSize,
                 QImage::Format_RGB32);
    image.fill(QColor(70, 72, 78));
    return image;
}

}  // namespace

TemplatePanel::TemplatePanel(WorkerBridge* bridge, TurntableFactory turntables, QWidget* parent)
    : QWidget(parent),
      bridge_(bridge),
      turntables_(std::move(turntables)),
      capture_(new QPushButton(tr("Capture templates"), this)),
      kind_(new QComboBox(this)),
      ring_(new CaptureRing(this)),
      reason_(new HintLabel(QString(), this)),
      progress_(new QProgressBar(this)),
      thumbnails_(new QListWidget(this)),
      retake_(new QPushButton(tr("Retake"), this)),
      cancel_(new QPushButton(tr("Cancel"), this)),
      save_(new QPushButton(tr("Save"), this)),
      status_(new QLabel(this)),
      libraries_(new QLabel(this)) {
    capture_->setObjectName("captureTemplates");
    kind_->setObjectName("captureKind");
    for (const core::ObjectKind kind : core::kAllObjectKinds)
        kind_->addItem(QString::fromStdString(core::kindName(kind)), int(kind));
    kind_->setToolTip(tr("The kind of object the guided capture's library is of"));
    kind_->hide();
    ring_->hide();
    reason_->setObjectName("captureReason");
    progress_->setObjectName("captureProgress");
    thumbnails_->setObjectName("captureThumbnails");
    retake_->setObjectName("retakeView");
    cancel_->setObjectName("cancelCapture");
    save_->setObjectName("saveLibrary");
    status_->setObjectName("captureStatus");
    libraries_->setObjectName("templateLibraries");

    progress_->setRange(0, 1);
    progress_->setValue(0);
    progress_->setFormat(tr("No capture"));
    thumbnails_->setViewMode(QListView::IconMode);
    thumbnails_->setIconSize(QSize(kThumbnailSize, kThumbnailSize));
    thumbnails_->setFlow(QListView::LeftToRight);
    thumbnails_->setWrapping(true);
    thumbnails_->setMovement(QListView::Static);
    thumbnails_->setSelectionMode(QAbstractItemView::SingleSelection);
    thumbnails_->setFixedHeight(kThumbnailSize + 30);
    retake_->setToolTip(tr("Captures the selected view again, with fresh sensor noise"));
    cancel_->setToolTip(tr("Stops the capture and discards its views"));
    save_->setToolTip(
        tr("Writes the library into the library folder and hands it to the pose "
           "stage"));
    status_->setWordWrap(true);
    libraries_->setWordWrap(true);

    auto* intro = new QLabel(
        tr("Teaches the pose estimator several views of the object under the laser."), this);
    intro->setWordWrap(true);
    auto* buttons = new QHBoxLayout;
    buttons->addWidget(retake_);
    buttons->addWidget(cancel_);
    buttons->addWidget(save_);
    auto* layout = new QVBoxLayout(this);
    layout->addWidget(intro);
    layout->addWidget(capture_);
    layout->addWidget(kind_);
    layout->addWidget(reason_);
    layout->addWidget(progress_);
    layout->addWidget(ring_, 0, Qt::AlignHCenter);
    layout->addWidget(thumbnails_);
    layout->addLayout(buttons);
    layout->addWidget(status_);
    layout->addWidget(libraries_);
    layout->addStretch(1);

    connect(capture_, &QPushButton::clicked, this, &TemplatePanel::startCapture);
    connect(retake_, &QPushButton::clicked, this, &TemplatePanel::retakeSelected);
    connect(cancel_, &QPushButton::clicked, this, &TemplatePanel::cancelCapture);
    connect(save_, &QPushButton::clicked, this, &TemplatePanel::saveLibrary);
    connect(thumbnails_, &QListWidget::itemSelectionChanged, this, &TemplatePanel::updateControls);
    libraries_->setText(bridge_ ? tr("Loaded libraries: asking the pipeline...")
                                : tr("Loaded libraries: none (no pipeline)"));
    setResult(nullptr);
}

void TemplatePanel::setParameters(const core::ParameterSet& params) {
    const bool reloaded = !haveParams_ || params.get(core::param::pose_library_dir) !=
                                              params_.get(core::param::pose_library_dir);
    params_ = params;
    haveParams_ = true;
    if (reloaded) refreshLibraries();
}

void TemplatePanel::setResult(const core::FrameResultPtr& result) {
    available_ = {};
    guidedAt_.reset();
    const bool locked = result && result->lock.locked && result->lock.target;
    if (!bridge_) {
        available_.unavailable = kNeedsDepth;
    } else if (!locked) {
        available_.unavailable = kNeedsLock;
    } else if (turntables_) {
        available_ = turntables_(*result, params_);
    } else if (!result->frame || !result->frame->hasDepth()) {
        available_.unavailable = kNeedsDepth;
    } else {
        // No turntable, but depth: the caregiver turns the object by hand.
        const cv::Rect2f box = result->lock.target->box;
        guidedAt_ = cv::Point(int(box.x + box.width / 2), int(box.y + box.height / 2));
        if (const auto kind = result->lock.target->kind; kind && !guided_)
            kind_->setCurrentIndex(kind_->findData(int(*kind)));
    }
    kind_->setVisible(guidedAt_.has_value() || guided_ != nullptr);
    feedGuided(result);
    updateControls();
}

void TemplatePanel::setTurntables(TurntableFactory turntables) {
    cancelCapture();
    turntables_ = std::move(turntables);
    setResult(nullptr);
    refreshLibraries();
}

void TemplatePanel::refreshLibraries() {
    if (!bridge_) return;
    bridge_->post(tr("list template libraries"),
                  [self = QPointer<TemplatePanel>(this)](core::FrameProcessor& processor) {
                      const core::TemplateLibraries libraries = processor.templateLibraries();
                      return [self, libraries] {
                          if (self) self->showLibraries(libraries);
                      };
                  });
}

void TemplatePanel::startCapture() {
    if (guidedAt_ && !pending_ && !saving_) return startGuided();
    if (!available_.turntable || pending_ || saving_) return;
    setup_ = available_;
    captureParams_ = params_;
    const int k = captureParams_.get(core::param::pose_capture_k);
    views_.assign(std::size_t(k), std::nullopt);
    ++generation_;
    advancing_ = true;
    saved_ = false;
    nextTake_ = k;  // the first pass uses takes 0..k-1, as captureTemplates() does
    thumbnails_->clear();
    for (int i = 0; i < k; ++i) setThumbnail(i, placeholder(), QString::number(i + 1));
    progress_->setRange(0, k);
    progress_->setValue(0);
    progress_->setFormat(tr("%v of %m views"));
    report(core::MessageLevel::Info, tr("Capturing %1 views of %2 (%3)")
                                         .arg(k)
                                         .arg(QString::fromStdString(setup_.name),
                                              QString::fromStdString(setup_.turntable->name())));
    requestView(0, 0);
}

void TemplatePanel::startGuided() {
    captureParams_ = params_;
    const int k = captureParams_.get(core::param::pose_capture_k);
    setup_ = {};
    setup_.kind = core::ObjectKind(kind_->currentData().toInt());
    setup_.name = core::kindName(setup_.kind);
    guided_ = std::make_shared<core::GuidedCapture>(setup_.name, setup_.kind, k, captureParams_,
                                                    guidedAt_);
    guidedLibrary_.reset();
    views_.assign(std::size_t(k), std::nullopt);
    ++generation_;
    saved_ = false;
    thumbnails_->clear();
    for (int i = 0; i < k; ++i) setThumbnail(i, placeholder(), QString::number(i + 1));
    progress_->setRange(0, k);
    progress_->setValue(0);
    progress_->setFormat(tr("%v of %m views"));
    ring_->setState(guided_->state());
    ring_->show();
    report(core::MessageLevel::Info,
           tr("Guided capture of %1 views of the %2: turn it by hand as the ring shows")
               .arg(k)
               .arg(QString::fromStdString(setup_.name)));
    updateControls();
}

void TemplatePanel::feedGuided(const core::FrameResultPtr& result) {
    if (!guided_ || guidedLibrary_ || pending_ || !result || !result->frame) return;
    pending_ = true;
    auto guided = guided_;
    const std::string sourceName = bridge_->sourceInfo().name;
    bridge_->post(
        tr("guided capture"), [self = QPointer<TemplatePanel>(this), guided, result, sourceName,
                               generation = generation_](core::FrameProcessor&) {
            const core::GuidedCaptureState state =
                result->segmentation ? guided->update(*result->frame, *result->segmentation)
                                     : guided->update(*result->frame);
            std::optional<core::TemplateView> view;
            QImage thumbnail;
            if (state.capturedNow) {
                view = guided->views().back();
                thumbnail = thumbnailOf(*result->frame, *view->cloud);
            }
            std::shared_ptr<const core::TemplateLibrary> library;
            if (state.done)
                library = std::make_shared<core::TemplateLibrary>(guided->library(sourceName));
            return [self, generation, state, view, thumbnail, library] {
                if (self) self->guidedStep(generation, state, view, thumbnail, library);
            };
        });
}

void TemplatePanel::guidedStep(std::uint64_t generation, const core::GuidedCaptureState& state,
                               const std::optional<core::TemplateView>& view,
                               const QImage& thumbnail,
                               const std::shared_ptr<const core::TemplateLibrary>& library) {
    if (generation != generation_) return;  // cancelled meanwhile
    pending_ = false;
    ring_->setState(state);
    status_->setText(QString::fromStdString(state.hint));
    if (view) {
        const int index = int(state.capturedYawsRad.size()) - 1;
        views_[std::size_t(index)] = view;
        setThumbnail(index, thumbnail.isNull() ? placeholder() : thumbnail,
                     QString::number(index + 1));
        progress_->setValue(capturedCount());
    }
    if (library) {
        guidedLibrary_ = library;
        report(core::MessageLevel::Info,
               tr("All %1 views taken: Save writes the library").arg(library->k));
    }
    updateControls();
}

void TemplatePanel::retakeSelected() {
    const int index = thumbnails_->currentRow();
    if (index < 0 || std::size_t(index) >= views_.size() || pending_ || saving_) return;
    // A retake of a view that failed resumes the capture; of a captured one, replaces it only.
    saved_ = false;
    if (guided_) {
        // The caregiver turns the object back to the view before and on again.
        if (index == 0) return;
        ++generation_;  // a frame on the worker measured before the retake is dropped
        pending_ = false;
        guidedLibrary_.reset();
        for (std::size_t i = std::size_t(index); i < views_.size(); ++i) {
            views_[i].reset();
            setThumbnail(int(i), placeholder(), QString::number(i + 1));
        }
        progress_->setValue(capturedCount());
        bridge_->post(tr("guided capture: retake from view %1").arg(index + 1),
                      [guided = guided_, index](core::FrameProcessor&) -> std::function<void()> {
                          guided->retakeFrom(index);
                          return [] {};
                      });
        report(core::MessageLevel::Info,
               tr("Retaking from view %1: turn the object back to view %2 and on again")
                   .arg(index + 1)
                   .arg(index));
        updateControls();
        return;
    }
    advancing_ = !views_[std::size_t(index)].has_value();
    report(core::MessageLevel::Info,
           tr("Retaking view %1 of %2").arg(index + 1).arg(views_.size()));
    requestView(index, nextTake_++);
}

void TemplatePanel::cancelCapture() {
    if (views_.empty() || saving_) return;
    const int done = capturedCount();
    const int k = int(views_.size());
    ++generation_;  // a view still on the worker is dropped when it arrives
    views_.clear();
    guided_.reset();
    guidedLibrary_.reset();
    ring_->hide();
    advancing_ = false;
    pending_ = false;
    saved_ = false;
    thumbnails_->clear();
    progress_->setRange(0, 1);
    progress_->setValue(0);
    progress_->setFormat(tr("No capture"));
    report(core::MessageLevel::Info,
           tr("Capture cancelled after %1 of %2 views; nothing was saved").arg(done).arg(k));
    updateControls();
}

void TemplatePanel::requestView(int index, int take) {
    pending_ = true;
    const int k = int(views_.size());
    auto turntable = setup_.turntable;
    const core::ParameterSet params = captureParams_;
    const std::uint64_t generation = generation_;
    setThumbnail(index, placeholder(), tr("%1 ...").arg(index + 1));
    bridge_->post(tr("capture view %1 of %2").arg(index + 1).arg(k),
                  [self = QPointer<TemplatePanel>(this), turntable, params, generation, index, k,
                   take](core::FrameProcessor&) {
                      ViewOutcome outcome;
                      core::Frame frame;
                      outcome.captured =
                          core::captureTurntableView(*turntable, index, k, take, params, &frame);
                      outcome.cameraFromTurntable = turntable->cameraFromTurntable();
                      outcome.sourceName = turntable->name();
                      if (outcome.captured.view) {
                          outcome.thumbnail = thumbnailOf(frame, *outcome.captured.view->cloud);
                      }
                      return [self, generation, index, outcome] {
                          if (self) self->viewDone(generation, index, outcome);
                      };
                  });
    updateControls();
}

void TemplatePanel::viewDone(std::uint64_t generation, int index, const ViewOutcome& outcome) {
    if (generation != generation_) return;  // cancelled meanwhile
    pending_ = false;
    const QString status = QString::fromStdString(outcome.captured.status);
    if (!outcome.captured.view) {
        advancing_ = false;
        setThumbnail(index, placeholder(), tr("%1 failed").arg(index + 1));
        thumbnails_->setCurrentRow(index);
        report(core::MessageLevel::Warning,
               tr("%1. The views captured so far are kept: select the failed view and Retake it, "
                  "or Cancel.")
                   .arg(status));
        return;
    }
    views_[std::size_t(index)] = outcome.captured.view;
    cameraFromTurntable_ = outcome.cameraFromTurntable;
    sourceName_ = outcome.sourceName;
    setThumbnail(index, outcome.thumbnail.isNull() ? placeholder() : outcome.thumbnail,
                 QString::number(index + 1));
    progress_->setValue(capturedCount());
    const int next = nextMissing();
    if (next < 0) {
        advancing_ = false;
        report(core::MessageLevel::Info, tr("%1. All %2 views captured: Save writes the library")
                                             .arg(status)
                                             .arg(views_.size()));
    } else if (advancing_) {
        status_->setText(status);
        requestView(next, next);
    } else {
        report(core::MessageLevel::Info, status);
    }
    updateControls();
}

void TemplatePanel::saveLibrary() {
    if (views_.empty() || nextMissing() >= 0 || pending_ || saving_) return;
    auto library = guidedLibrary_ ? std::make_shared<core::TemplateLibrary>(*guidedLibrary_)
                                  : std::make_shared<core::TemplateLibrary>(assembledLibrary());
    const std::string root = params_.get(core::param::pose_library_dir);
    const std::string dir =
        (std::filesystem::path(root.empty() ? core::defaultTemplateDir() : root) / setup_.name)
            .string();
    saving_ = true;
    updateControls();
    bridge_->post(
        tr("save template library %1").arg(QString::fromStdString(setup_.name)),
        [self = QPointer<TemplatePanel>(this), library, dir](core::FrameProcessor& processor) {
            std::string error;
            try {
                core::saveTemplateLibrary(*library, dir);
                processor.addTemplateLibrary(library);
            } catch (const std::exception& e) {
                error = e.what();
            }
            const core::TemplateLibraries libraries = processor.templateLibraries();
            return [self, library, dir, error, libraries] {
                if (!self) return;
                self->saving_ = false;
                self->showLibraries(libraries);
                const QString where = QString::fromStdString(dir);
                if (error.empty()) {
                    self->saved_ = true;
                    self->report(core::MessageLevel::Info,
                                 tr("Saved %1 (%2 views) to %3; the pose stage uses it now")
                                     .arg(QString::fromStdString(library->name))
                                     .arg(library->k)
                                     .arg(where));
                    emit self->librarySaved(where);
                } else {
                    self->report(core::MessageLevel::Error,
                                 tr("Could not save the library to %1: %2. The views are kept: "
                                    "fix the folder (pose.library_dir) and Save again.")
                                     .arg(where, QString::fromStdString(error)));
                }
                self->updateControls();
            };
        });
}

core::TemplateLibrary TemplatePanel::assembledLibrary() const {
    std::vector<core::TemplateView> views;
    for (const auto& view : views_) views.push_back(*view);
    return core::assembleLibrary(setup_.name, setup_.kind, sourceName_, cameraFromTurntable_,
                                 std::move(views), captureParams_);
}

int TemplatePanel::nextMissing() const {
    const auto missing = std::find_if(views_.begin(), views_.end(),
                                      [](const auto& view) { return !view.has_value(); });
    return missing == views_.end() ? -1 : int(missing - views_.begin());
}

int TemplatePanel::capturedCount() const {
    return int(std::count_if(views_.begin(), views_.end(),
                             [](const auto& view) { return view.has_value(); }));
}

void TemplatePanel::setThumbnail(int index, const QImage& image, const QString& text) {
    while (thumbnails_->count() <= index) thumbnails_->addItem(QString());
    QListWidgetItem* item = thumbnails_->item(index);
    item->setIcon(QIcon(QPixmap::fromImage(image)));
    item->setText(text);
}

void TemplatePanel::updateControls() {
    const bool guiding = guided_ && !guidedLibrary_;
    const bool busy = pending_ || advancing_ || saving_ || guiding;
    const int k = haveParams_ ? params_.get(core::param::pose_capture_k) : 0;
    capture_->setEnabled(!busy && (available_.turntable != nullptr || guidedAt_));
    QString reason;
    if (busy) {
        reason = saving_   ? tr("Saving the library...")
                 : guiding ? tr("Guided capture: turn the object as the ring shows")
                           : tr("Capturing views...");
    } else if (guidedAt_) {
        reason = tr("Guided capture of %1 views of the locked object: turn it by hand on the "
                    "table while the camera watches")
                     .arg(k);
    } else if (!available_.turntable) {
        reason = QString::fromStdString(available_.unavailable);
    } else {
        reason = tr("Captures %1 views of %2 (%3)")
                     .arg(k)
                     .arg(QString::fromStdString(available_.name),
                          QString::fromStdString(available_.turntable->name()));
    }
    capture_->setToolTip(reason);
    reason_->setText(reason);
    kind_->setEnabled(!guided_);
    const bool haveViews = !views_.empty();
    retake_->setEnabled(haveViews && !pending_ && !saving_ && thumbnails_->currentRow() >= 0);
    cancel_->setEnabled(haveViews && !saving_);
    save_->setEnabled(haveViews && !busy && !saved_ && nextMissing() < 0);
}

void TemplatePanel::showLibraries(const core::TemplateLibraries& libraries) {
    QStringList lines;
    if (libraries.loaded.empty()) {
        lines << tr("Loaded libraries: none yet");
    } else {
        QStringList names;
        for (const auto& library : libraries.loaded) {
            names << tr("%1 (%2 views)").arg(QString::fromStdString(library->name)).arg(library->k);
        }
        lines << tr("Loaded libraries: %1").arg(names.join(QStringLiteral(", ")));
    }
    for (const std::string& error : libraries.errors) {
        lines << tr("Not loaded: %1").arg(QString::fromStdString(error));
        // The list is shown again after every save: each reason is logged once.
        if (std::find(shownLibraryErrors_.begin(), shownLibraryErrors_.end(), error) ==
            shownLibraryErrors_.end()) {
            emit logMessage(core::MessageLevel::Warning,
                            tr("Template library left out: %1").arg(QString::fromStdString(error)));
        }
    }
    shownLibraryErrors_ = libraries.errors;
    libraries_->setText(lines.join('\n'));
}

void TemplatePanel::report(core::MessageLevel level, const QString& text) {
    status_->setText(text);
    emit logMessage(level, text);
}

}  // namespace lasergrasp::ui
