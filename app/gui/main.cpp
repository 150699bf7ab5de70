// lasergrasp: the GUI. Parses arguments, opens the source (the simulation by default) and builds
// the pipeline, opens the main window; with --screenshot it runs a fixed number of frames (every
// one processed, so the picture does not depend on the machine's speed), saves the window and
// exits.

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>

#include <QVTKOpenGLNativeWidget.h>
#include <QApplication>
#include <QCommandLineParser>
#include <QCoreApplication>
#include <QFileInfo>
#include <QMessageBox>
#include <QPointF>
#include <QRegularExpression>
#include <QSurfaceFormat>
#include <QTimer>

#include "FreedMemory.h"
#include "SimulatedTurntables.h"
#include "SourceOpening.h"
#include "lasergrasp/Version.h"
#include "params/ParameterTable.h"
#include "runtime/Pipeline.h"
#include "sensor/FrameLimitSource.h"
#include "sim/SceneLoader.h"
#include "sim/SimulatedArmSetup.h"
#include "sim/SimulatedSource.h"
#include "ui/MainWindow.h"
#include "ui/WorkerBridge.h"

namespace {

using lasergrasp::core::MessageLevel;

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitBadArguments = 2;
constexpr std::uint64_t kDefaultScreenshotFrames = 30;
constexpr int kScreenshotTimeoutMs = 120000;  ///< generous: llvmpipe on 2 busy cores is slow

/// Everything the command line asks for, validated.
struct Options {
    QString source;  ///< --source URI; empty: the simulation of --scene
    QString scene = "demo";
    QString paramsFile;
    QString screenshot;
    std::optional<std::uint64_t> frames;
    std::optional<QSize> size;
    std::optional<int> seed;
    std::optional<QPointF> aim;  ///< image pixel the laser points at for the whole run
};

/// Parses the arguments. Prints help or version and returns an exit code when the program should
/// stop (also for bad arguments, after a message on stderr).
std::optional<int> parseArguments(const QStringList& arguments, Options& options) {
    QCommandLineParser parser;
    parser.setApplicationDescription(
        QStringLiteral("%1.\nOpens the main window on a simulated tabletop; with --screenshot, "
                       "runs N frames, saves the window as PNG, prints its path and exits.\n"
                       "Exit codes: 0 done, 1 failed (no display, no screenshot), 2 bad "
                       "arguments.")
            .arg(lasergrasp::kDescription));
    const QCommandLineOption help({"h", "help"}, "Show this help and exit.");
    const QCommandLineOption version("version", "Show the version and exit.");
    const QCommandLineOption source(
        "source",
        "Where frames come from (default sim:demo): sim:demo, sim:SCENE.json, video:FILE, "
        "images:DIR, tum:DIR, pcd:DIR, rosbag:FILE, openni2:[DEVICE].",
        "URI");
    const QCommandLineOption scene("scene", "Scene: 'demo' or a JSON scene file (default demo).",
                                   "demo|FILE", "demo");
    const QCommandLineOption params("params", "Load parameters from a JSON file.", "FILE");
    const QCommandLineOption screenshot("screenshot", "Save the window as PNG and exit.", "FILE");
    const QCommandLineOption frames(
        "frames", "Stop the source after N frames (default 30 with --screenshot, else endless).",
        "N");
    const QCommandLineOption size("size", "Window size (default 1280x800).", "WxH");
    const QCommandLineOption seed("seed", "Seed of the simulation (parameter sim.seed).", "S");
    const QCommandLineOption aim(
        "aim",
        "Aim the simulated laser at image pixel X,Y from the first frame on, instead of its "
        "scripted path (until the mouse moves over the image).",
        "X,Y");
    parser.addOptions({help, version, source, scene, params, screenshot, frames, size, seed, aim});

    auto bad = [](const QString& message) {
        std::fprintf(stderr, "lasergrasp: %s\nTry 'lasergrasp --help'.\n", qPrintable(message));
        return kExitBadArguments;
    };
    if (!parser.parse(arguments)) return bad(parser.errorText());
    if (parser.isSet(help)) {
        std::printf("%s", qPrintable(parser.helpText()));
        return kExitOk;
    }
    if (parser.isSet(version)) {
        std::printf("lasergrasp %s\n", lasergrasp::kVersion);
        return kExitOk;
    }
    if (!parser.positionalArguments().isEmpty()) {
        return bad("unexpected argument '" + parser.positionalArguments().first() + "'");
    }
    options.source = parser.value(source);
    options.scene = parser.value(scene);
    if (!options.source.isEmpty() && parser.isSet(scene)) return bad("give --source or --scene");
    options.paramsFile = parser.value(params);
    options.screenshot = parser.value(screenshot);
    if (parser.isSet(frames)) {
        bool ok = false;
        const qulonglong n = parser.value(frames).toULongLong(&ok);
        if (!ok || n == 0)
            return bad("--frames needs a positive whole number, not '" + parser.value(frames) +
                       "'");
        options.frames = n;
    }
    if (parser.isSet(size)) {
        const auto match = QRegularExpression("^(\\d{2,5})x(\\d{2,5})$").match(parser.value(size));
        if (!match.hasMatch())
            return bad("--size needs WxH, e.g. 1280x800, not '" + parser.value(size) + "'");
        options.size = QSize(match.captured(1).toInt(), match.captured(2).toInt());
    }
    if (parser.isSet(seed)) {
        bool ok = false;
        const int s = parser.value(seed).toInt(&ok);
        if (!ok) return bad("--seed needs a whole number, not '" + parser.value(seed) + "'");
        options.seed = s;
    }
    if (parser.isSet(aim)) {
        const QString number = QStringLiteral("([0-9]+(?:\\.[0-9]*)?)");
        const auto match = QRegularExpression("^" + number + "\\s*,\\s*" + number + "$")
                               .match(parser.value(aim).trimmed());
        if (!match.hasMatch()) {
            return bad("--aim needs an image pixel X,Y, e.g. 320,240, not '" + parser.value(aim) +
                       "'");
        }
        options.aim = QPointF(match.captured(1).toDouble(), match.captured(2).toDouble());
    }
    if (!options.screenshot.isEmpty() &&
        QFileInfo(options.screenshot).suffix().compare("png", Qt::CaseInsensitive) != 0) {
        return bad("--screenshot needs a file name ending in .png, not '" + options.screenshot +
                   "'");
    }
    return std::nullopt;
}

/// The parameters the session starts with: defaults, then --params, then --seed.
std::optional<lasergrasp::core::ParameterSet> startParameters(const Options& options) {
    lasergrasp::core::ParameterSet params;
    try {
        if (!options.paramsFile.isEmpty()) {
            params = lasergrasp::core::ParameterSet::load(options.paramsFile.toStdString());
        }
        if (options.seed) params.set(lasergrasp::core::param::sim_seed, *options.seed);
    } catch (const lasergrasp::core::ParameterError& e) {
        std::fprintf(stderr, "lasergrasp: %s\n", e.what());
        return std::nullopt;
    }
    return params;
}

/// The source of --source, or the simulation of --scene. A camera or recording that cannot be
/// opened falls back to the demo scene, as a scene that cannot be used does (`warning` then
/// says why). `scene` becomes the scene the simulation renders and `simulation` the simulated
/// source inside any wrapper (null for a camera or recording: no simulated arm or turntable).
std::unique_ptr<lasergrasp::core::FrameSource> makeSource(
    const Options& options, const lasergrasp::core::ParameterSet& params,
    std::optional<std::uint64_t> frames, std::string& warning, lasergrasp::core::Scene& scene,
    lasergrasp::core::SimulatedSource*& simulation) {
    using lasergrasp::core::SimulatedSource;
    std::unique_ptr<lasergrasp::core::FrameSource> source;
    QString sceneName = options.scene;
    if (!options.source.isEmpty() && !options.source.startsWith("sim:")) {
        try {
            // A screenshot processes every frame of a recording, as fast as it can.
            const double speed = options.screenshot.isEmpty() ? 1.0 : 0.0;
            source = lasergrasp::app::openNamedSource(options.source.toStdString(), params,
                                                      {speed, false})
                         .source;
        } catch (const std::exception& e) {
            warning = std::string("could not open ") + options.source.toStdString() + ": " +
                      e.what() + "; using the demo scene";
            sceneName = "demo";
        }
    } else if (options.source.startsWith("sim:")) {
        sceneName = options.source.mid(4);
    }
    if (!source) {
        auto loaded = lasergrasp::core::loadSceneOrDemo(sceneName.toStdString());
        if (warning.empty()) warning = loaded.warning;
        try {
            source = std::make_unique<SimulatedSource>(loaded.scene, params, /*realtime=*/true);
            scene = loaded.scene;
        } catch (const lasergrasp::core::SceneError& e) {
            // A scene that loads but cannot be rendered is bad input like one that does not load.
            warning = "could not use scene " + sceneName.toStdString() + ": " + e.what() +
                      "; using the demo scene";
            scene = lasergrasp::core::demoScene();
            source = std::make_unique<SimulatedSource>(scene, params, /*realtime=*/true);
        }
        simulation = static_cast<SimulatedSource*>(source.get());
    }
    if (frames) {
        source = std::make_unique<lasergrasp::core::FrameLimitSource>(std::move(source), *frames);
    }
    return source;
}

/// The pipeline of the session: with the simulated Jaco and its world when the source is the
/// simulation, without an arm otherwise (the simulated arm acts only on the simulated table).
std::unique_ptr<lasergrasp::core::FrameProcessor> makePipeline(
    const lasergrasp::core::ParameterSet& params, lasergrasp::core::SimulatedSource* simulation) {
    if (!simulation) return std::make_unique<lasergrasp::core::Pipeline>(params);
    return std::make_unique<lasergrasp::core::Pipeline>(
        params, lasergrasp::core::simulatedArmSetup(*simulation, params));
}

/// File > Open recording: a recording as a session with a pipeline without arm (the simulated
/// arm acts only on the simulated table) and no turntable.
lasergrasp::ui::Session openRecordingSession(const std::string& uri,
                                             const lasergrasp::core::ParameterSet& params) {
    auto opened = lasergrasp::app::openNamedSource(uri, params, {1.0, false});
    return {std::move(opened.source), makePipeline(params, nullptr), {}};
}

/// Saves the window once the source has ended and its last result is drawn, then quits.
void scheduleScreenshot(lasergrasp::ui::MainWindow& window, lasergrasp::ui::WorkerBridge& bridge,
                        const QString& path) {
    auto* poll = new QTimer(&window);
    poll->setInterval(50);
    QObject::connect(poll, &QTimer::timeout, &window, [&window, &bridge, path, poll] {
        if (!bridge.drained()) return;
        poll->stop();
        // The worker queues its last messages (why the source stopped) to this thread before it
        // reports itself drained; this timer may come first. Delivered now, they are in the log
        // panel of the screenshot, not only on stderr after it.
        QCoreApplication::sendPostedEvents();
        // Logged before the grab: the screenshot shows the log panel, which must say it too.
        if (!bridge.latest().result) {
            window.log(MessageLevel::Warning,
                       "the source delivered no frame; saving the window anyway");
        }
        const QImage image = window.grabWindow();
        if (!image.save(path)) {
            std::fprintf(stderr, "lasergrasp: could not write the screenshot %s\n",
                         qPrintable(path));
            QCoreApplication::exit(kExitFailure);
            return;
        }
        std::printf("%s\n", qPrintable(QFileInfo(path).absoluteFilePath()));
        std::fflush(stdout);
        QCoreApplication::exit(bridge.latest().result ? kExitOk : kExitFailure);
    });
    poll->start();
    QTimer::singleShot(kScreenshotTimeoutMs, &window, [] {
        std::fprintf(stderr, "lasergrasp: no screenshot after %d s: the source did not end\n",
                     kScreenshotTimeoutMs / 1000);
        QCoreApplication::exit(kExitFailure);
    });
}

}  // namespace

int main(int argc, char** argv) {
    lasergrasp::app::keepFreedMemoryInProcess();
    Options options;
    {
        // --help, --version and argument errors must work without a display, so they are
        // handled before the QApplication (which needs one) exists.
        QCoreApplication parsing(argc, argv);
        QCoreApplication::setApplicationName("lasergrasp");
        QCoreApplication::setApplicationVersion(lasergrasp::kVersion);
        if (const auto exitCode = parseArguments(QCoreApplication::arguments(), options)) {
            return *exitCode;
        }
    }
    const auto params = startParameters(options);
    if (!params) return kExitBadArguments;
    if (std::getenv("DISPLAY") == nullptr && std::getenv("WAYLAND_DISPLAY") == nullptr &&
        std::getenv("QT_QPA_PLATFORM") == nullptr) {
        std::fprintf(stderr,
                     "lasergrasp: no display (DISPLAY is not set). Headless, run it as\n"
                     "  xvfb-run -a -s \"-screen 0 1280x1024x24\" lasergrasp --screenshot "
                     "out.png\n");
        return kExitFailure;
    }

    QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
    QApplication app(argc, argv);
    QApplication::setOrganizationName(lasergrasp::ui::MainWindow::kOrganization);
    QApplication::setApplicationName(lasergrasp::ui::MainWindow::kApplication);
    QApplication::setApplicationVersion(lasergrasp::kVersion);
    QApplication::setStyle("Fusion");  // the same look on every desktop, and in screenshots

    const bool screenshotMode = !options.screenshot.isEmpty();
    std::string sceneWarning;
    lasergrasp::core::Scene scene;
    lasergrasp::core::SimulatedSource* simulation = nullptr;
    auto source = makeSource(
        options, *params,
        screenshotMode ? options.frames.value_or(kDefaultScreenshotFrames) : options.frames,
        sceneWarning, scene, simulation);
    if (options.aim && !simulation) {
        std::fprintf(stderr, "lasergrasp: --aim aims the simulated laser; %s has none\n",
                     source->name().c_str());
        return kExitBadArguments;
    }
    if (options.aim &&
        !source->aimLaserAt(cv::Point2f(float(options.aim->x()), float(options.aim->y())))) {
        std::fprintf(stderr, "lasergrasp: --aim %g,%g is outside the camera image\n",
                     options.aim->x(), options.aim->y());
        return kExitBadArguments;
    }
    // The worker destroys the pipeline (and the simulated arm in it) before the source.
    std::unique_ptr<lasergrasp::core::FrameProcessor> pipeline;
    try {
        pipeline = makePipeline(*params, simulation);
    } catch (const std::exception& e) {
        // A missing or broken resource the stages need (the laser detector's weights): say
        // which, in the terminal and in a dialog, rather than die.
        const QString text = QStringLiteral("Cannot start the pipeline: %1").arg(e.what());
        std::fprintf(stderr, "lasergrasp: %s\n", text.toLocal8Bit().constData());
        if (!screenshotMode) QMessageBox::critical(nullptr, QStringLiteral("LaserGrasp"), text);
        return kExitFailure;
    }
    lasergrasp::ui::WorkerBridge bridge(std::move(source), std::move(pipeline));
    // A screenshot shows the lock's history and the log: with dropped frames it would depend
    // on the machine's load.
    if (screenshotMode) bridge.setLockstep(true);

    lasergrasp::ui::MainWindow window(
        bridge, *params,
        {screenshotMode,
         simulation ? lasergrasp::app::simulatedTurntables(std::move(scene))
                    : lasergrasp::ui::TurntableFactory{},
         openRecordingSession});
    if (options.size) {
        window.resize(*options.size);
    }
    window.log(
        MessageLevel::Info,
        QStringLiteral("LaserGrasp %1, source: %2").arg(lasergrasp::kVersion, bridge.sourceName()));
    if (!sceneWarning.empty()) {
        window.log(MessageLevel::Warning, QString::fromStdString(sceneWarning));
    }
    if (!options.paramsFile.isEmpty()) {
        window.log(MessageLevel::Info, "Parameters loaded from " + options.paramsFile);
    }
    if (options.aim) {
        window.log(MessageLevel::Info, QStringLiteral("Laser aimed at pixel %1,%2 (--aim)")
                                           .arg(options.aim->x())
                                           .arg(options.aim->y()));
    }
    if (screenshotMode) {
        scheduleScreenshot(window, bridge, options.screenshot);
    } else {
        window.log(MessageLevel::Info, "Move the mouse over the image to aim the laser.");
    }

    window.show();
    bridge.start();
    const int code = app.exec();
    bridge.stop();
    return code;
}
