#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "common/Paths.h"
#include "params/ParameterTable.h"
#include "vision/LaserDetector.h"
#include "vision/LaserWeights.h"

using namespace lasergrasp::core;

namespace {

/// A weights file written for one test into the build's temporary folder.
std::string writeWeights(const std::string& name, const std::string& text) {
    const auto path = std::filesystem::temp_directory_path() / ("lasergrasp-weights-" + name);
    std::ofstream(path) << text;
    return path.string();
}

/// What loading `text` says, or "" when it loads.
std::string loadError(const std::string& name, const std::string& text) {
    try {
        loadLaserWeights(writeWeights(name, text));
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "";
}

const char* const kSet =
    R"({"halo_median": 1, "halo_upper": 2, "roundness": 3, "saturated_near": 4,
        "saturated_far": 5, "bias": -6})";

}  // namespace

TEST(LaserWeights, TheShippedWeightsLoadWithTheirProvenance) {
    const std::string path = resolveResourcePath(ParameterSet().get(param::vision_laser_weights));
    const LaserWeightSet set = loadLaserWeights(path);
    // A dot needs evidence: with every feature at zero the score is well below 0.
    EXPECT_LT(set.plain.bias, -5.0);
    EXPECT_LT(set.merged.bias, -5.0);
    EXPECT_LT(set.tinted.bias, -5.0);
    EXPECT_NE(set.provenance.find("sim.seed"), std::string::npos) << set.provenance;
    EXPECT_NE(set.provenance.find("real_data"), std::string::npos) << set.provenance;
}

TEST(LaserWeights, AFileIsReadAsWritten) {
    const std::string text = std::string(R"({"schema": 1, "plain": )") + kSet + R"(, "merged": )" +
                             kSet + R"(, "tinted": )" + kSet +
                             R"(, "provenance": {"fitted_on": "x"}})";
    const LaserWeightSet set = loadLaserWeights(writeWeights("good.json", text));
    EXPECT_DOUBLE_EQ(set.plain.haloUpper, 2.0);
    EXPECT_DOUBLE_EQ(set.merged.saturatedFar, 5.0);
    EXPECT_DOUBLE_EQ(set.merged.bias, -6.0);
    EXPECT_DOUBLE_EQ(set.tinted.roundness, 3.0);
    EXPECT_EQ(set.provenance, "fitted_on: x");
}

TEST(LaserWeights, TheAddedLightWeightsAreReadAndMayBeAbsent) {
    const std::string withAdded =
        R"({"halo_median": 0, "halo_upper": 0, "roundness": 0, "saturated_near": 0,
            "saturated_far": 0, "added_known": -2, "added_light": 0.05, "bias": -1})";
    const std::string text = std::string(R"({"schema": 1, "plain": )") + withAdded +
                             R"(, "merged": )" + kSet + R"(, "tinted": )" + kSet + "}";
    const LaserWeightSet set = loadLaserWeights(writeWeights("added.json", text));
    EXPECT_DOUBLE_EQ(set.merged.addedKnown, 0.0) << "absent: 0";
    LaserCandidate c;
    c.addedKnown = true;
    c.addedLight = 100.0;
    EXPECT_DOUBLE_EQ(laserScore(set.plain, laserFeaturesOf(c)), -1.0 - 2.0 + 5.0);
    c.addedLight = 1000.0;  // capped
    EXPECT_DOUBLE_EQ(laserScore(set.plain, laserFeaturesOf(c)), -1.0 - 2.0 + 15.0);
    c.addedKnown = false;  // the learnt scene does not know this place
    EXPECT_DOUBLE_EQ(laserScore(set.plain, laserFeaturesOf(c)), -1.0);
}

TEST(LaserWeights, BadFilesSayWhatIsWrong) {
    EXPECT_NE(loadError("none.json", "").find("not valid JSON"), std::string::npos);
    EXPECT_NE(loadError("schema.json", R"({"schema": 2})").find("not a schema 1"),
              std::string::npos);
    const std::string noMerged = std::string(R"({"schema": 1, "plain": )") + kSet + "}";
    EXPECT_NE(loadError("merged.json", noMerged).find("no \"merged\" weights"), std::string::npos);
    const std::string noTinted =
        std::string(R"({"schema": 1, "plain": )") + kSet + R"(, "merged": )" + kSet + "}";
    EXPECT_NE(loadError("tinted.json", noTinted).find("no \"tinted\" weights"), std::string::npos);
    const std::string text = R"({"schema": 1, "plain": {"halo_median": "high"}, "merged": {}})";
    EXPECT_NE(loadError("text.json", text).find("plain.halo_median is missing or not a number"),
              std::string::npos);
    try {
        loadLaserWeights("/nonexistent/weights.json");
        FAIL() << "a missing file loaded";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/weights.json: cannot open"),
                  std::string::npos);
    }
}

TEST(LaserWeights, ADetectorWithoutItsWeightsSaysSo) {
    ParameterSet params;
    params.set(param::vision_laser_weights, std::string("/nonexistent/laser.json"));
    EXPECT_THROW(LaserDetector detector(params), std::runtime_error);
}
