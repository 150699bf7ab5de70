#include "ui/HintLabel.h"

namespace lasergrasp::ui {

HintLabel::HintLabel(const QString& text, QWidget* parent) : QLabel(text, parent) {
    setWordWrap(true);
    setEnabled(false);
}

}  // namespace lasergrasp::ui
