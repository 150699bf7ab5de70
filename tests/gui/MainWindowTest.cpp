#include <filesystem>

#include <QDir>
#include <QMouseEvent>
#include <QSpinBox>
#include <QPushButton>
#include <QSettings>
#include <QStatusBar>
#include <QTest>
#include <gtest/gtest.h>

#include "SyntheticSource.h"
#include "lasergrasp/Version.h"
#include "pipeline/Pipeline.h"
#include "ui/CloudView.h"
#include "ui/ImageView.h"
#include "ui/MainWindow.h"
#include "ui/ParameterPanel.h"

namespace lasergrasp::ui {
namespace {

namespace fs = std::filesystem;
using test::SyntheticSource;

/// Each test gets its own settings folder, so that no test reads or writes the user's.
class MainWindowTest : public ::testing::Test {
protected:
    void SetUp() override {
        settingsDir_ = fs::path(::testing::TempDir()) / "lasergrasp_settings" /
                       ::testing::UnitTest::GetInstance()->current_test_info()->name();
        fs::remove_all(settingsDir_);
        QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope,
                           QString::fromStdString(settingsDir_.string()));
    }

    bool settingsWritten() const {
        return QSettings(MainWindow::kOrganization, MainWindow::kApplication)
            .contains("window/geometry");
    }

    static std::unique_ptr<WorkerBridge> makeBridge(std::uint64_t frames) {
        return std::make_unique<WorkerBridge>(std::make_unique<SyntheticSource>(frames),
                                              std::make_unique<core::Pipeline>());
    }

    fs::path settingsDir_;
};

/// Colours in a region of an image: a blank 3D view has one or two, a drawn cloud many.
int distinctColours(const QImage& image, const QRect& region) {
    QSet<QRgb> colours;
    for (int y = region.top(); y <= region.bottom(); y += 2) {
        for (int x = region.left(); x <= region.right(); x += 2) colours.insert(image.pixel(x, y));
    }
    return colours.size();
}

TEST_F(MainWindowTest, ShowsTheLastFrameAndItsCloudAndGrabsTheWholeWindow) {
    auto bridge = makeBridge(12);
    MainWindow window(*bridge, core::ParameterSet(), {/*screenshotMode=*/true});
    window.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
    EXPECT_TRUE(window.imageView()->message().contains("Waiting for the camera"));
    bridge->start();
    ASSERT_TRUE(QTest::qWaitFor([&] { return bridge->drained(); }, 30000));

    EXPECT_EQ(window.imageView()->image().size(), QSize(160, 120));
    EXPECT_GT(window.cloudView()->pointCount(), 0u);
    EXPECT_TRUE(window.windowTitle().contains(kVersion));
    EXPECT_TRUE(window.imageView()->message().isEmpty());  // a normal end is no problem

    const QImage grabbed = window.grabWindow();
    ASSERT_EQ(grabbed.size(), window.size());
    const QRect cloudArea(window.cloudView()->mapTo(&window, QPoint(0, 0)),
                          window.cloudView()->size());
    EXPECT_GT(distinctColours(grabbed, cloudArea), 50) << "the 3D view is missing in the grab";
    const QRect imageArea(window.imageView()->mapTo(&window, QPoint(0, 0)),
                          window.imageView()->size());
    EXPECT_GT(distinctColours(grabbed, imageArea), 50) << "the image is missing in the grab";
    window.close();
}

TEST_F(MainWindowTest, TheUnavailableButtonsAreInTheWindowDisabled) {
    auto bridge = makeBridge(1);
    MainWindow window(*bridge, core::ParameterSet(), {true});
    for (const char* name : {"captureTemplates", "executeGrasp", "stopArm"}) {
        SCOPED_TRACE(name);
        auto* button = window.findChild<QPushButton*>(name);
        ASSERT_NE(button, nullptr);
        EXPECT_FALSE(button->isEnabled());
        EXPECT_FALSE(button->toolTip().isEmpty());
    }
}

TEST_F(MainWindowTest, TheMouseAimsTheLaserAndEditedParametersReachTheSource) {
    auto source = std::make_unique<SyntheticSource>(3);
    SyntheticSource* raw = source.get();  // owned by the worker
    WorkerBridge bridge(std::move(source), std::make_unique<core::Pipeline>());
    MainWindow window(bridge, core::ParameterSet(), {/*screenshotMode=*/false});
    window.show();
    bridge.start();
    ASSERT_TRUE(QTest::qWaitFor([&] { return bridge.drained(); }, 10000));
    ASSERT_TRUE(QTest::qWaitFor([&] { return !window.imageView()->image().isNull(); }, 5000));

    ImageView* view = window.imageView();
    const QPointF centreOfPixel = view->imageToWidget().map(QPointF(40.5, 60.5));
    QMouseEvent move(QEvent::MouseMove, centreOfPixel, Qt::NoButton, Qt::NoButton,
                     Qt::NoModifier);
    QCoreApplication::sendEvent(view, &move);
    ASSERT_TRUE(raw->lastAim().has_value());
    EXPECT_NEAR(raw->lastAim()->x, 40.0, 1e-3);
    EXPECT_NEAR(raw->lastAim()->y, 60.0, 1e-3);

    const core::ParameterSpec* intSpec = nullptr;
    for (const auto& spec : core::parameterTable()) {
        if (spec.type == core::ParameterType::Int && !intSpec) intSpec = &spec;
    }
    ASSERT_NE(intSpec, nullptr);
    auto* box = qobject_cast<QSpinBox*>(window.parameterPanel()->editor(intSpec->key));
    ASSERT_NE(box, nullptr);
    box->setValue(int(intSpec->max));
    ASSERT_TRUE(raw->lastParameters().has_value());
    EXPECT_EQ(raw->lastParameters()->getInt(intSpec->key), int(intSpec->max));
    window.close();
}

TEST_F(MainWindowTest, ASourceWithoutFramesSaysSo) {
    auto bridge = makeBridge(0);
    MainWindow window(*bridge, core::ParameterSet(), {true});
    window.show();
    bridge->start();
    ASSERT_TRUE(QTest::qWaitFor([&] { return bridge->drained(); }, 10000));
    ASSERT_TRUE(QTest::qWaitFor(
        [&] { return window.imageView()->message().contains("ended"); }, 5000))
        << window.imageView()->message().toStdString();
}

TEST_F(MainWindowTest, LayoutPersistsExceptInScreenshotMode) {
    {
        auto bridge = makeBridge(1);
        MainWindow window(*bridge, core::ParameterSet(), {/*screenshotMode=*/true});
        window.show();
        window.close();
    }
    EXPECT_FALSE(settingsWritten());
    {
        auto bridge = makeBridge(1);
        MainWindow window(*bridge, core::ParameterSet(), {false});
        window.show();
        window.resize(1000, 700);
        ASSERT_TRUE(QTest::qWaitFor([&] { return window.size() == QSize(1000, 700); }, 5000));
        window.close();
    }
    EXPECT_TRUE(settingsWritten());
    auto bridge = makeBridge(1);
    MainWindow restored(*bridge, core::ParameterSet(), {false});
    EXPECT_EQ(restored.size(), QSize(1000, 700));
    MainWindow screenshot(*bridge, core::ParameterSet(), {true});
    EXPECT_EQ(screenshot.size(), QSize(1280, 800));  // the fixed default, not the user's
}

}  // namespace
}  // namespace lasergrasp::ui
