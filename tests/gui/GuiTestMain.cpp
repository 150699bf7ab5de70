// Test main of the GUI tests: a QApplication on a real X display (Xvfb when headless).

#include <cstdio>
#include <cstdlib>
#include <vector>

#include <unistd.h>

#include <QVTKOpenGLNativeWidget.h>
#include <gtest/gtest.h>
#include <QApplication>
#include <QSurfaceFormat>
#include <opencv2/core/utility.hpp>

namespace {

/// Runs this same command under xvfb-run; returns only when that fails.
int reexecUnderXvfb(const std::vector<char*>& originalArgv) {
    std::vector<char*> args{const_cast<char*>("xvfb-run"), const_cast<char*>("-a"),
                            const_cast<char*>("-s"), const_cast<char*>("-screen 0 1280x1024x24")};
    args.insert(args.end(), originalArgv.begin(), originalArgv.end());
    args.push_back(nullptr);
    execvp(args[0], args.data());
    std::perror("gui_tests: DISPLAY is not set and xvfb-run could not be started");
    return 1;
}

}  // namespace

int main(int argc, char** argv) {
    const std::vector<char*> originalArgv(argv, argv + argc);  // InitGoogleTest strips its flags
    ::testing::InitGoogleTest(&argc, argv);
    if (::testing::GTEST_FLAG(list_tests)) return RUN_ALL_TESTS();  // test discovery: no display
    if (std::getenv("DISPLAY") == nullptr) return reexecUnderXvfb(originalArgv);

#if defined(__SANITIZE_THREAD__)
    // ThreadSanitizer cannot see the synchronisation inside uninstrumented libraries: every
    // parallel_for_ on OpenCV's TBB pool would be reported as a race. Serial OpenCV leaves the
    // project's own threads (capture, processing, GUI) under its eye.
    cv::setNumThreads(1);
#endif
    QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
    QApplication app(argc, argv);
    QApplication::setStyle("Fusion");
    return RUN_ALL_TESTS();
}
