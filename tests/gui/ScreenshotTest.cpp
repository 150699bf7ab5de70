#include <filesystem>
#include <iostream>

#include <QProcess>
#include <QProcessEnvironment>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "lasergrasp/Version.h"
#include "support/ImageCompare.h"

namespace lasergrasp::test {
namespace {

namespace fs = std::filesystem;

// Metric: SSIM (grey, Gaussian 11x11, sigma 1.5) of the whole 1280x800 window >= 0.97, and of
// every 80x80 tile >= 0.90. Two runs on this machine give 1.0 for both: the simulation is seeded,
// run-dependent text is hidden in screenshot mode, anti-aliasing is off. The thresholds leave
// room for another Mesa or FreeType build drawing points and glyphs slightly differently, and
// were checked against real regressions (measured against the baseline: SSIM / worst tile):
//   another seed 0.953 / 0.34     another frame (laser elsewhere) 0.954 / 0.35
//   blank 3D view 0.873 / 0.06    blank image view 0.886 / 0.18    shifted 4 px 0.822 / 0.23
//   empty right panels 0.911 / 0.41   empty log 0.976 / 0.56   image overlay gone 0.985 / 0.53
//   status bar text gone 0.994 / 0.81
// The whole-window mean alone misses a lost log, overlay or status text; the tile check
// catches them.
constexpr double kMinSsim = 0.97;
constexpr double kMinTileSsim = 0.90;
constexpr int kTimeoutMs = 240000;  // llvmpipe on two cores shared with a build can be slow

struct GuiRun {
    int exitCode = -1;
    QString out;
    QString err;
};

/// Runs the real `lasergrasp` executable; without `display` it runs with DISPLAY unset.
GuiRun runGui(const QStringList& arguments, bool display = true) {
    QProcess process;
    if (!display) {
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.remove("DISPLAY");
        env.remove("WAYLAND_DISPLAY");
        process.setProcessEnvironment(env);
    }
    process.start(LASERGRASP_GUI_EXE, arguments);
    GuiRun run;
    if (!process.waitForStarted(10000)) {
        run.err = "could not start " LASERGRASP_GUI_EXE;
        return run;
    }
    if (!process.waitForFinished(kTimeoutMs)) {
        process.kill();
        process.waitForFinished();
        run.err = "timed out";
        return run;
    }
    run.exitCode = process.exitStatus() == QProcess::NormalExit ? process.exitCode() : -1;
    run.out = QString::fromLocal8Bit(process.readAllStandardOutput());
    run.err = QString::fromLocal8Bit(process.readAllStandardError());
    return run;
}

std::string outputPath(const std::string& name) {
    fs::create_directories(LASERGRASP_GUI_TEST_OUTPUT);
    const fs::path path = fs::path(LASERGRASP_GUI_TEST_OUTPUT) / name;
    fs::remove(path);
    return path.string();
}

TEST(ScreenshotTest, MainWindowMatchesTheBaseline) {
    const std::string path = outputPath("main_window.png");
    const GuiRun run = runGui({"--screenshot", QString::fromStdString(path), "--frames", "30",
                            "--seed", "1", "--size", "1280x800"});
    ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
    EXPECT_TRUE(run.out.contains(QString::fromStdString(path))) << run.out.toStdString();
    const cv::Mat actual = cv::imread(path, cv::IMREAD_COLOR);
    ASSERT_FALSE(actual.empty()) << path;
    EXPECT_EQ(actual.cols, 1280);
    EXPECT_EQ(actual.rows, 800);
    const auto result =
        compareWithBaseline(actual, LASERGRASP_SOURCE_DIR "/tests/baselines/main_window.png",
                            LASERGRASP_GUI_TEST_OUTPUT, kMinSsim, kMinTileSsim);
    EXPECT_TRUE(result);
    std::cout << "main window against its baseline: " << result.message() << "\n";
}

TEST(ScreenshotTest, AMissingSceneFallsBackToTheDemoWithAWarning) {
    const std::string path = outputPath("missing_scene.png");
    const GuiRun run = runGui({"--screenshot", QString::fromStdString(path), "--frames", "2",
                            "--scene", "/nonexistent/scene.json"});
    ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
    EXPECT_TRUE(run.err.contains("/nonexistent/scene.json")) << run.err.toStdString();
    EXPECT_TRUE(run.err.contains("demo")) << run.err.toStdString();
    EXPECT_FALSE(cv::imread(path).empty());
}

TEST(ArgumentsTest, HelpAndVersionWorkWithoutADisplay) {
    const GuiRun version = runGui({"--version"}, /*display=*/false);
    EXPECT_EQ(version.exitCode, 0) << version.err.toStdString();
    EXPECT_TRUE(version.out.startsWith(QStringLiteral("lasergrasp ") + kVersion))
        << version.out.toStdString();
    const GuiRun help = runGui({"--help"}, false);
    EXPECT_EQ(help.exitCode, 0);
    for (const char* option : {"--scene", "--params", "--screenshot", "--frames", "--size",
                               "--seed", "--version"}) {
        EXPECT_TRUE(help.out.contains(option)) << option;
    }
}

TEST(ArgumentsTest, BadArgumentsExitWithCode2AndAMessage) {
    const QList<QStringList> bad = {{"--frames", "many"},
                                    {"--frames", "0"},
                                    {"--size", "big"},
                                    {"--seed", "x"},
                                    {"--bogus"},
                                    {"stray"},
                                    {"--screenshot", "out.bmpx"},
                                    {"--params", "/nonexistent/params.json"}};
    for (const QStringList& arguments : bad) {
        SCOPED_TRACE(arguments.join(' ').toStdString());
        const GuiRun run = runGui(arguments, /*display=*/false);
        EXPECT_EQ(run.exitCode, 2) << run.err.toStdString();
        EXPECT_TRUE(run.err.startsWith("lasergrasp: ")) << run.err.toStdString();
    }
    EXPECT_TRUE(runGui({"--params", "/nonexistent/params.json"}, false)
                    .err.contains("/nonexistent/params.json"));
}

}  // namespace
}  // namespace lasergrasp::test
