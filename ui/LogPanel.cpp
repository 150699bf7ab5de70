#include "ui/LogPanel.h"

#include <QFontDatabase>
#include <QHBoxLayout>
#include <QPushButton>
#include <QTime>
#include <QVBoxLayout>

namespace lasergrasp::ui {

namespace {

/// Colours readable on the default light and dark palettes alike.
const char* levelColor(core::MessageLevel level) {
    switch (level) {
        case core::MessageLevel::Info:
            return "#3b7fc4";
        case core::MessageLevel::Warning:
            return "#c77700";
        case core::MessageLevel::Error:
            return "#d32f2f";
    }
    return "#000000";
}

}  // namespace

const char* LogPanel::levelName(core::MessageLevel level) {
    switch (level) {
        case core::MessageLevel::Info:
            return "info";
        case core::MessageLevel::Warning:
            return "warning";
        case core::MessageLevel::Error:
            return "error";
    }
    return "?";
}

LogPanel::LogPanel(QWidget* parent) : QWidget(parent), view_(new QPlainTextEdit(this)) {
    view_->setReadOnly(true);
    view_->setMaximumBlockCount(kMaxLines);
    view_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
    view_->setLineWrapMode(QPlainTextEdit::NoWrap);
    view_->setObjectName("log");

    auto* clear = new QPushButton(tr("Clear"), this);
    clear->setToolTip(tr("Remove every message from the log"));
    connect(clear, &QPushButton::clicked, this, [this] {
        view_->clear();
        lines_ = 0;
    });

    auto* buttons = new QVBoxLayout;
    buttons->addWidget(clear);
    buttons->addStretch(1);
    auto* layout = new QHBoxLayout(this);
    layout->addWidget(view_, 1);
    layout->addLayout(buttons);
}

int LogPanel::lineCount() const {
    return std::min(lines_, kMaxLines);
}

QString LogPanel::text() const {
    return view_->toPlainText();
}

void LogPanel::append(core::MessageLevel level, const QString& text) {
    QString html;
    if (timestamps_) {
        html += QStringLiteral("<span style=\"color:#808080\">%1</span>&nbsp;&nbsp;")
                    .arg(QTime::currentTime().toString("HH:mm:ss.zzz"));
    }
    const QString tag = QString(levelName(level)).leftJustified(7, ' ').replace(' ', "&nbsp;");
    // Warnings and errors are coloured whole so they stand out; info only by its tag.
    const QString body = level == core::MessageLevel::Info
                             ? text.toHtmlEscaped()
                             : QStringLiteral("<span style=\"color:%1\">%2</span>")
                                   .arg(levelColor(level), text.toHtmlEscaped());
    html += QStringLiteral("<span style=\"color:%1\"><b>%2</b></span>&nbsp;&nbsp;%3")
                .arg(levelColor(level), tag, body);
    view_->appendHtml(html);
    ++lines_;
}

}  // namespace lasergrasp::ui
