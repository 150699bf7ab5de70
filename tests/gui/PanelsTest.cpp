#include <gtest/gtest.h>
#include <QCoreApplication>
#include <QHelpEvent>
#include <QToolTip>

#include "ui/GraspPanel.h"
#include "ui/TemplatePanel.h"

namespace lasergrasp::ui {
namespace {

/// Asks a widget for its tooltip as a hovering mouse would, and returns what Qt shows.
QString shownTooltip(QWidget& widget) {
    QHelpEvent help(QEvent::ToolTip, QPoint(5, 5), widget.mapToGlobal(QPoint(5, 5)));
    QCoreApplication::sendEvent(&widget, &help);
    const QString text = QToolTip::isVisible() ? QToolTip::text() : QString();
    QToolTip::hideText();
    return text;
}

TEST(PanelsTest, CaptureTemplatesIsDisabledAndSaysWhy) {
    TemplatePanel panel;
    panel.show();
    QPushButton* capture = panel.captureButton();
    EXPECT_EQ(capture->text(), "Capture templates");
    EXPECT_FALSE(capture->isEnabled());
    EXPECT_TRUE(capture->toolTip().contains("issue 5")) << capture->toolTip().toStdString();
    EXPECT_EQ(shownTooltip(*capture), capture->toolTip());  // shown although disabled
}

TEST(PanelsTest, GraspButtonsAreDisabledAndSayWhy) {
    GraspPanel panel;
    panel.show();
    EXPECT_EQ(panel.executeButton()->text(), "Execute grasp");
    EXPECT_FALSE(panel.executeButton()->isEnabled());
    EXPECT_TRUE(panel.executeButton()->toolTip().contains("issue 6"));
    EXPECT_EQ(shownTooltip(*panel.executeButton()), panel.executeButton()->toolTip());

    EXPECT_EQ(panel.stopButton()->text(), "Stop");
    EXPECT_FALSE(panel.stopButton()->isEnabled());
    EXPECT_EQ(panel.stopButton()->toolTip(), "Nothing to stop: the arm is not moving");
    EXPECT_EQ(shownTooltip(*panel.stopButton()), panel.stopButton()->toolTip());
}

}  // namespace
}  // namespace lasergrasp::ui
