#pragma once

#include <QLabel>

namespace lasergrasp::ui {

/// A short explanatory note under a control (why it is disabled, what it will do): word-wrapped
/// and drawn in the palette's disabled colour, so it reads as a hint, not as an instruction.
class HintLabel : public QLabel {
    Q_OBJECT
public:
    explicit HintLabel(const QString& text, QWidget* parent = nullptr);
};

}  // namespace lasergrasp::ui
