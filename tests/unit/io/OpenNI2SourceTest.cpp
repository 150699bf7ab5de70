// No camera is connected here: the no-device paths are what runs.
#include <gtest/gtest.h>

#include "io/OpenNI2Source.h"
#include "io/OpenSource.h"
#include "io/SourceError.h"
#include "support/TempFolder.h"

using namespace lasergrasp::core;

TEST(OpenNI2Source, ListingDevicesWorksWithoutAny) {
    std::vector<CameraDevice> devices;
    EXPECT_NO_THROW(devices = listOpenNI2Devices());
    for (const auto& d : devices) EXPECT_FALSE(d.uri.empty());
}

TEST(OpenNI2Source, NoCameraIsAClearErrorNotACrash) {
    if (!listOpenNI2Devices().empty()) GTEST_SKIP() << "a camera is connected";
    try {
        openSource(SourceUri::parse("openni2:"), {});
        FAIL() << "no camera, yet it opened";
    } catch (const SourceError& e) {
        EXPECT_NE(std::string(e.what()).find("no camera connected"), std::string::npos);
    }
}

class OpenNI2Recording : public lasergrasp::test::TempFolderTest {};

TEST_F(OpenNI2Recording, ABrokenOniFileFailsToOpenWithTheReason) {
    const std::string oni = write("broken.oni", "not an OpenNI recording");
    try {
        OpenNI2Source source(oni);
        FAIL() << "a broken .oni opened";
    } catch (const SourceError& e) {
        EXPECT_NE(std::string(e.what()).find("failed to open"), std::string::npos) << e.what();
    }
}
