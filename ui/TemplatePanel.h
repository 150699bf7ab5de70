#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <QComboBox>
#include <QImage>
#include <QLabel>
#include <QListWidget>
#include <QProgressBar>
#include <QPushButton>
#include <QWidget>

#include "params/ParameterTable.h"
#include "pose/GuidedCapture.h"
#include "pose/TemplateCapture.h"
#include "runtime/FrameProcessor.h"
#include "runtime/Worker.h"

namespace lasergrasp::ui {

class CaptureRing;
class WorkerBridge;

/// What capturing templates of a locked object needs: a turntable carrying it and the library's
/// name and kind, or why capture is not possible.
struct CaptureSetup {
    std::shared_ptr<core::TurntableSource> turntable;  ///< null: no capture, see `unavailable`
    std::string name;                                  ///< library and folder name, e.g. "cup"
    core::ObjectKind kind = core::ObjectKind::Cup;
    std::string unavailable;  ///< why there is no turntable
};

/// The turntable for the object a locked result shows, built with the given parameters. Called
/// on the GUI thread for each locked result shown, so it must be cheap: the turntable renders
/// only when a capture runs it, on the worker thread.
using TurntableFactory =
    std::function<CaptureSetup(const core::FrameResult&, const core::ParameterSet&)>;

/// Template library controls: captures k views (pose.capture.k) of the locked object on a
/// turntable, one worker command per view, or, on a source with depth and no turntable, guided
/// while the caregiver turns the object by hand (core::GuidedCapture, one worker command per
/// shown frame, its ring of target turns on show); a progress bar and a thumbnail per view;
/// retakes a selected view, cancels, and saves the library into the library folder and the
/// running pipeline. Lists the pipeline's libraries and the ones that failed to load. A failed view
/// or save is reported in the panel and the log and keeps every view captured so far.
class TemplatePanel : public QWidget {
    Q_OBJECT
public:
    /// Why capture is disabled while nothing is locked.
    static const char* const kNeedsLock;
    /// Why capture is disabled without a turntable on a source without depth.
    static const char* const kNeedsDepth;
    /// Side of a view's thumbnail, pixels.
    static constexpr int kThumbnailSize = 64;

    /// Runs captures through `bridge` with the turntables of `turntables`; without either,
    /// capture is guided (kNeedsDepth without depth). The bridge must outlive the panel.
    explicit TemplatePanel(WorkerBridge* bridge = nullptr, TurntableFactory turntables = {},
                           QWidget* parent = nullptr);

    /// The parameters captures and saves use; lists the libraries again when the first
    /// parameters arrive and when pose.library_dir changes (the pipeline reloads them).
    void setParameters(const core::ParameterSet& params);
    /// Takes the newest result: capture is possible while it holds a lock on an object the
    /// turntable factory knows.
    void setResult(const core::FrameResultPtr& result);
    /// Asks the pipeline for its libraries; the list updates when the answer arrives.
    void refreshLibraries();
    /// The turntables of a new source (none for a camera or recording): a capture in progress
    /// is cancelled, since its turntable went with the old source.
    void setTurntables(TurntableFactory turntables);

    QPushButton* captureButton() const { return capture_; }
    QPushButton* retakeButton() const { return retake_; }
    QPushButton* cancelButton() const { return cancel_; }
    QPushButton* saveButton() const { return save_; }
    QProgressBar* progressBar() const { return progress_; }
    /// One item per view, in index order; select one for Retake.
    QListWidget* thumbnails() const { return thumbnails_; }
    /// The last capture or save message (errors included).
    QLabel* statusLabel() const { return status_; }
    /// The pipeline's libraries and load errors.
    QLabel* librariesLabel() const { return libraries_; }
    /// The views of the current capture by index; nullopt where none is captured yet.
    const std::vector<std::optional<core::TemplateView>>& views() const { return views_; }
    /// Whether a view command is on the worker.
    bool viewPending() const { return pending_; }
    /// The guided capture's ring; hidden unless a guided capture runs.
    CaptureRing* ring() const { return ring_; }
    /// The kind a guided capture's library is of (preset from the lock when it knows it).
    QComboBox* kindBox() const { return kind_; }

signals:
    /// A message for the log.
    void logMessage(lasergrasp::core::MessageLevel level, const QString& text);
    /// A library was written to `dir` and added to the pipeline.
    void librarySaved(const QString& dir);

private:
    /// A view as the worker hands it back.
    struct ViewOutcome {
        core::CapturedView captured;
        QImage thumbnail;
        Eigen::Isometry3d cameraFromTurntable = Eigen::Isometry3d::Identity();
        std::string sourceName;
    };

    void startCapture();
    void startGuided();
    /// Hands the newest frame to the guided capture on the worker, unless one is still there.
    void feedGuided(const core::FrameResultPtr& result);
    void guidedStep(std::uint64_t generation, const core::GuidedCaptureState& state,
                    const std::optional<core::TemplateView>& view, const QImage& thumbnail,
                    const std::shared_ptr<const core::TemplateLibrary>& library);
    void retakeSelected();
    void cancelCapture();
    void saveLibrary();
    void requestView(int index, int take);
    void viewDone(std::uint64_t generation, int index, const ViewOutcome& outcome);
    /// The turntable capture's views as a library.
    core::TemplateLibrary assembledLibrary() const;
    /// The lowest view index not captured yet, or -1.
    int nextMissing() const;
    int capturedCount() const;
    void setThumbnail(int index, const QImage& image, const QString& text);
    void updateControls();
    /// Lists the loaded libraries and why others were not loaded, and logs each such reason the
    /// panel did not show before: in a tab of a dock alone, a refused library goes unnoticed.
    void showLibraries(const core::TemplateLibraries& libraries);
    /// Shows `text` in the panel and logs it.
    void report(core::MessageLevel level, const QString& text);

    WorkerBridge* bridge_;
    TurntableFactory turntables_;
    core::ParameterSet params_;
    bool haveParams_ = false;
    std::vector<std::string> shownLibraryErrors_;  ///< of the last showLibraries()
    CaptureSetup available_;                       ///< for the next capture, from the newest result
    std::optional<cv::Point> guidedAt_;  ///< the locked object's pixel: a guided capture can start

    // The capture in progress or last finished; views_ is empty when there is none.
    CaptureSetup setup_;
    core::ParameterSet captureParams_;
    std::vector<std::optional<core::TemplateView>> views_;
    Eigen::Isometry3d cameraFromTurntable_ = Eigen::Isometry3d::Identity();
    std::string sourceName_;
    std::uint64_t generation_ = 0;  ///< views of an older generation (cancelled) are dropped
    bool pending_ = false;          ///< a view command is on the worker
    bool advancing_ = false;        ///< capture the next missing view when one arrives
    bool saving_ = false;
    bool saved_ = false;  ///< the views on show are the saved library
    int nextTake_ = 0;    ///< sensor noise of the next retake, distinct from every take so far
    /// The guided capture in progress (used on the worker thread only), and its library once done.
    std::shared_ptr<core::GuidedCapture> guided_;
    std::shared_ptr<const core::TemplateLibrary> guidedLibrary_;

    QPushButton* capture_;
    QComboBox* kind_;
    CaptureRing* ring_;
    QLabel* reason_;
    QProgressBar* progress_;
    QListWidget* thumbnails_;
    QPushButton* retake_;
    QPushButton* cancel_;
    QPushButton* save_;
    QLabel* status_;
    QLabel* libraries_;
};

}  // namespace lasergrasp::ui
