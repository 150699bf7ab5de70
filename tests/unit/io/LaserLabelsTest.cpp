#include <gtest/gtest.h>

#include "io/LaserLabels.h"
#include "support/TempFolder.h"

using namespace lasergrasp::core;

namespace {
class LaserLabels : public lasergrasp::test::TempFolderTest {};
}  // namespace

TEST_F(LaserLabels, LabelsRoundTripAndABadLineNamesItsNumber) {
    std::map<std::uint64_t, LaserLabel> labels;
    labels[0] = {true, {12.5f, 40.0f}, 3};
    labels[4] = {false, {}, std::nullopt};
    writeLaserLabels(path("labels.csv"), labels);
    const auto back = readLaserLabels(path("labels.csv"));
    ASSERT_EQ(back.size(), 2u);
    EXPECT_TRUE(back.at(0).visible);
    EXPECT_FLOAT_EQ(back.at(0).pixel.x, 12.5f);
    EXPECT_EQ(back.at(0).object, 3);
    EXPECT_FALSE(back.at(4).visible);
    EXPECT_FALSE(back.at(4).object);
    write("bad.csv", "frame,visible,x,y\n0,1,3,4\n1,yes,3,4\n");
    try {
        readLaserLabels(path("bad.csv"));
        FAIL() << "a bad line must not read";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
    }
    write("headless.csv", "0,1,3,4\n");
    EXPECT_THROW(readLaserLabels(path("headless.csv")), std::runtime_error);
}

TEST_F(LaserLabels, ACoordinateNoFloatHoldsIsRefusedNamingFileAndLine) {
    for (const char* bad : {"1e300", "-1e39", "inf", "nan", "12px", ""}) {
        write("bad.csv", std::string("frame,visible,x,y\n0,1,3,4\n1,1,7,") + bad + "\n");
        try {
            readLaserLabels(path("bad.csv"));
            ADD_FAILURE() << "y = '" << bad << "' must not read";
        } catch (const std::runtime_error& e) {
            EXPECT_EQ(std::string(e.what()), path("bad.csv") + ", line 3: y is '" + bad +
                                                 "', not a finite pixel coordinate");
        }
    }
    // The largest float is a coordinate still (however far outside any image).
    write("edge.csv", "frame,visible,x,y\n0,1,3.4028234e38,-4\n");
    EXPECT_FLOAT_EQ(readLaserLabels(path("edge.csv")).at(0).pixel.x, 3.4028234e38f);
}
