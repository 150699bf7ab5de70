#pragma once

#include <string>

#include <gtest/gtest.h>

namespace lasergrasp::test {

/// Absolute path of a file under ../shared/data (third-party data, may be absent).
std::string sharedDataPath(const std::string& relative);

/// Whether a file under ../shared/data exists.
bool hasSharedData(const std::string& relative);

/// Absolute path of a file in the source tree (e.g. "resources/scenes/demo.json").
std::string sourcePath(const std::string& relative);

}  // namespace lasergrasp::test

/// Skips the current test with a clear message when a shared-data file is absent.
#define LASERGRASP_REQUIRE_SHARED_DATA(relative)                                 \
    do {                                                                         \
        if (!::lasergrasp::test::hasSharedData(relative)) {                      \
            GTEST_SKIP() << "shared data not found: "                            \
                         << ::lasergrasp::test::sharedDataPath(relative)         \
                         << " (../shared/data is optional; this test needs it)"; \
        }                                                                        \
    } while (0)
