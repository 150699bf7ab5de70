#include "ui/TemplatePanel.h"

#include <QLabel>
#include <QVBoxLayout>

#include "ui/HintLabel.h"

namespace lasergrasp::ui {

const char* const TemplatePanel::kCaptureUnavailable =
    "Template capture needs the template library and the turntable capture, which are not built "
    "yet (issue 5)";

TemplatePanel::TemplatePanel(QWidget* parent)
    : QWidget(parent), capture_(new QPushButton(tr("Capture templates"), this)) {
    capture_->setObjectName("captureTemplates");
    capture_->setEnabled(false);
    capture_->setToolTip(tr(kCaptureUnavailable));

    auto* intro = new QLabel(
        tr("Teaches the pose estimator several views of the object under the laser."), this);
    intro->setWordWrap(true);
    auto* layout = new QVBoxLayout(this);
    layout->addWidget(intro);
    layout->addWidget(capture_);
    layout->addWidget(new HintLabel(tr(kCaptureUnavailable), this));
    layout->addStretch(1);
}

}  // namespace lasergrasp::ui
