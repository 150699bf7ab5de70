#include "ui/GraspPanel.h"

#include <QHBoxLayout>
#include <QVBoxLayout>

#include "ui/HintLabel.h"

namespace lasergrasp::ui {

const char* const GraspPanel::kExecuteUnavailable =
    "Grasp execution needs grasp planning and the arm, which are not built yet (issue 6)";
const char* const GraspPanel::kStopUnavailable = "Nothing to stop: the arm is not moving";

GraspPanel::GraspPanel(QWidget* parent)
    : QWidget(parent),
      execute_(new QPushButton(tr("Execute grasp"), this)),
      stop_(new QPushButton(tr("Stop"), this)) {
    execute_->setObjectName("executeGrasp");
    execute_->setEnabled(false);
    execute_->setToolTip(tr(kExecuteUnavailable));
    stop_->setObjectName("stopArm");
    stop_->setEnabled(false);
    stop_->setToolTip(tr(kStopUnavailable));

    auto* buttons = new QHBoxLayout;
    buttons->addWidget(execute_, 2);
    buttons->addWidget(stop_, 1);
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(buttons);
    layout->addWidget(new HintLabel(tr(kExecuteUnavailable), this));
    layout->addStretch(1);
}

}  // namespace lasergrasp::ui
