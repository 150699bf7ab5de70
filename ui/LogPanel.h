#pragma once

#include <QPlainTextEdit>
#include <QString>
#include <QWidget>

#include "runtime/Worker.h"

namespace lasergrasp::ui {

/// The message log: one timestamped line per message, coloured by level (info, warning,
/// error). Fed by the worker's messages and the window's own.
class LogPanel : public QWidget {
    Q_OBJECT
public:
    /// Oldest lines are dropped beyond this, so a long session keeps a bounded log.
    static constexpr int kMaxLines = 5000;

    explicit LogPanel(QWidget* parent = nullptr);

    /// "info", "warning" or "error".
    static const char* levelName(core::MessageLevel level);

    /// Timestamps are on by default; screenshots turn them off to be reproducible.
    void setTimestampsShown(bool shown) { timestamps_ = shown; }
    /// Number of messages shown.
    int lineCount() const;
    /// The log as plain text.
    QString text() const;

public slots:
    /// Appends one message.
    void append(lasergrasp::core::MessageLevel level, const QString& text);

private:
    QPlainTextEdit* view_;
    bool timestamps_ = true;
    int lines_ = 0;
};

}  // namespace lasergrasp::ui
