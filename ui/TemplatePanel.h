#pragma once

#include <QPushButton>
#include <QWidget>

namespace lasergrasp::ui {

/// Template library controls. "Capture templates" stays disabled, its tooltip saying why, until
/// the template library and its capture exist (issue 5).
class TemplatePanel : public QWidget {
    Q_OBJECT
public:
    /// Why capture is disabled; shown as the button's tooltip and under it.
    static const char* const kCaptureUnavailable;

    explicit TemplatePanel(QWidget* parent = nullptr);

    QPushButton* captureButton() const { return capture_; }

private:
    QPushButton* capture_;
};

}  // namespace lasergrasp::ui
