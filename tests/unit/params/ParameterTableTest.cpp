#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>

#include "params/ParameterTable.h"

using namespace lasergrasp::core;

namespace {
std::string tempPath(const std::string& name) {
    return (std::filesystem::temp_directory_path() / name).string();
}
}  // namespace

TEST(ParameterTable, RowsAreWellFormed) {
    std::set<std::string> keys;
    for (const auto& spec : parameterTable()) {
        EXPECT_TRUE(keys.insert(spec.key).second) << "duplicate key " << spec.key;
        EXPECT_FALSE(spec.doc.empty()) << spec.key;
        EXPECT_NE(spec.key.find('.'), std::string::npos) << spec.key << " has no stage prefix";
        if (spec.type == ParameterType::Int || spec.type == ParameterType::Double) {
            EXPECT_LT(spec.min, spec.max) << spec.key;
        }
        // Every default must pass its own validation.
        ParameterSet set;
        EXPECT_NO_THROW(set.set(spec.key, spec.defaultValue)) << spec.key;
    }
}

TEST(ParameterSet, StartsAtDefaultsAndSetsValidValues) {
    ParameterSet p;
    EXPECT_DOUBLE_EQ(p.get(param::sim_noise_sigma_z0_mm), 0.93);
    p.set(param::sim_noise_sigma_z0_mm, 1.5);
    EXPECT_DOUBLE_EQ(p.get(param::sim_noise_sigma_z0_mm), 1.5);
    p.set(param::sim_fps, 25);  // an int is accepted for a double
    EXPECT_DOUBLE_EQ(p.get(param::sim_fps), 25.0);
    p.set(param::sim_noise_enabled, false);
    EXPECT_FALSE(p.get(param::sim_noise_enabled));
}

TEST(ParameterSet, RejectsOutOfRangeWrongTypeAndUnknownKeysWithMessages) {
    ParameterSet p;
    try {
        p.set(param::sim_fps, 1000.0);
        FAIL() << "out of range accepted";
    } catch (const ParameterError& e) {
        EXPECT_NE(std::string(e.what()).find("sim.fps"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("outside"), std::string::npos) << e.what();
    }
    EXPECT_THROW(p.set("sim.fps", std::string("fast")),
                 ParameterError);  // untyped: checked at run time
    EXPECT_THROW(p.set("sim.seed", 2.5), ParameterError);
    EXPECT_THROW(p.set("no.such.key", 1), ParameterError);
    EXPECT_THROW(p.set(param::sim_fps, std::nan("")), ParameterError);
    EXPECT_DOUBLE_EQ(p.get(param::sim_fps), 30.0) << "a rejected value must change nothing";
}

TEST(ParameterSet, JsonRoundTrip) {
    ParameterSet p;
    p.set(param::sim_seed, 42);
    p.set(param::sim_laser_tremor_deg, 0.5);
    p.set(param::sim_noise_enabled, false);
    const ParameterSet back = ParameterSet::fromJson(p.toJson());
    EXPECT_TRUE(back == p);
    EXPECT_FALSE(back == ParameterSet());
}

TEST(ParameterSet, MissingKeysKeepDefaults) {
    const auto p = ParameterSet::fromJson(R"({"schema": 1, "parameters": {"sim.seed": 7}})");
    EXPECT_EQ(p.get(param::sim_seed), 7);
    EXPECT_DOUBLE_EQ(p.get(param::sim_fps), 30.0);
}

TEST(ParameterSet, BadJsonListsEveryProblem) {
    EXPECT_THROW(ParameterSet::fromJson("{not json"), ParameterError);
    EXPECT_THROW(ParameterSet::fromJson(R"({"schema": 1})"), ParameterError);
    EXPECT_THROW(ParameterSet::fromJson(R"({"schema": 99, "parameters": {}})"), ParameterError);
    try {
        ParameterSet::fromJson(
            R"({"schema": 1, "parameters": {"sim.fps": -1, "sim.typo": 3, "sim.seed": [1]}})");
        FAIL() << "bad values accepted";
    } catch (const ParameterError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("sim.fps"), std::string::npos) << msg;
        EXPECT_NE(msg.find("sim.typo"), std::string::npos) << msg;
        EXPECT_NE(msg.find("unsupported JSON value"), std::string::npos) << msg;
    }
}

TEST(ParameterSet, HostileJsonIsAnErrorNeverACrashOrAWrappedValue) {
    const auto problem = [](const std::string& json) {
        try {
            ParameterSet::fromJson(json);
        } catch (const ParameterError& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    // A string schema once threw the JSON library's own type error past every handler.
    EXPECT_EQ(problem(R"({"schema": "1", "parameters": {}})"),
              "unsupported schema version \"1\" (this build reads 1)");
    EXPECT_EQ(problem(R"({"parameters": {}})"),
              "unsupported schema version none (this build reads 1)");
    EXPECT_EQ(problem(R"({"schema": 1, "parameters": {"sim.seed": 4294967303}})"),
              "sim.seed: 4294967303 does not fit an integer");
    EXPECT_EQ(problem(R"({"schema": 1, "parameters": {"sim.seed": -4294967303}})"),
              "sim.seed: -4294967303 does not fit an integer");
    EXPECT_NE(problem(R"({"schema": 1, "parameters": {"sim.seed": 1e400}})").find("not valid JSON"),
              std::string::npos);
    // 80 000 levels are refused while parsing; a value nested within the depth limit is named by
    // its type (dumped or copied whole, it overflowed the stack).
    const std::string deep = std::string(80000, '[') + std::string(80000, ']');
    EXPECT_EQ(problem(R"({"schema": 1, "parameters": {"sim.seed": )" + deep + "}}"),
              "not valid JSON: nested more than 64 levels deep (io.limits.json_depth)");
    const std::string nested = std::string(20, '[') + std::string(20, ']');
    EXPECT_EQ(problem(R"({"schema": 1, "parameters": {"sim.seed": )" + nested + "}}"),
              "sim.seed: unsupported JSON value (array)");
    EXPECT_EQ(problem(R"({"schema": )" + nested + R"(, "parameters": {}})"),
              "unsupported schema version array (this build reads 1)");
}

TEST(ParameterSet, FileSaveLoadAndErrorsNameTheFile) {
    const std::string path = tempPath("lasergrasp_params_test.json");
    ParameterSet p;
    p.set(param::cloud_display_stride, 3);
    p.save(path);
    EXPECT_TRUE(ParameterSet::load(path) == p);
    EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));

    std::ofstream(path) << "{\"schema\": 1, \"parameters\": {\"cloud.display_stride\": 99}}";
    try {
        ParameterSet::load(path);
        FAIL() << "out of range file accepted";
    } catch (const ParameterError& e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
    std::remove(path.c_str());
    EXPECT_THROW(ParameterSet::load(path), ParameterError);
}
