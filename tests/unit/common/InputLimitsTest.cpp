#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/InputLimits.h"
#include "common/JsonInput.h"
#include "common/MeshLoader.h"
#include "common/SceneError.h"
#include "common/WholeFile.h"
#include "io/CheckedPcd.h"
#include "params/InputLimitParameters.h"

namespace lasergrasp::core {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

/// `levels` arrays nested in each other: "[[...]]".
std::string nestedArrays(int levels) {
    return std::string(std::size_t(levels), '[') + std::string(std::size_t(levels), ']');
}

/// What parseJsonWithin says of `text`, or "" when it took it.
std::string jsonRefusal(const std::string& text, int maxDepth) {
    try {
        parseJsonWithin<nlohmann::json>(text, maxDepth);
    } catch (const JsonInputError& e) {
        return e.what();
    }
    return "";
}

/// What `read` throws as an `Error`, or "" when it throws nothing.
template <typename Error, typename Read>
std::string messageOf(Read read) {
    try {
        read();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

/// Every test starts and ends with the parameter table's limits in force.
class InputLimitsTest : public ::testing::Test {
protected:
    void SetUp() override {
        setInputLimits(inputLimitsFrom(ParameterSet()));
        dir_ = fs::temp_directory_path() /
               ("lasergrasp-input-limits-" +
                std::to_string(::testing::UnitTest::GetInstance()->current_test_info()->line()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override {
        setInputLimits(inputLimitsFrom(ParameterSet()));
        fs::remove_all(dir_);
    }

    /// A sparse file of `mib` MiB (no disk used) beginning with `head`.
    fs::path sparseFile(const std::string& name, const std::string& head, int mib) const {
        const fs::path path = dir_ / name;
        std::ofstream(path, std::ios::binary) << head;
        fs::resize_file(path, std::uintmax_t(mib) << 20);
        return path;
    }

    fs::path dir_;
};

TEST_F(InputLimitsTest, TheDefaultsAreTheParameterTablesAndParametersChangeThem) {
    EXPECT_EQ(inputLimits().textFileBytes(), std::uint64_t{64} << 20);
    EXPECT_EQ(inputLimits().jsonDepth, 64);
    EXPECT_EQ(inputLimits().cloudPoints, 50'000'000);
    ParameterSet params;
    params.set(param::io_limits_text_file_mib, 2);
    params.set(param::io_limits_cloud_points, 5000);
    setInputLimits(inputLimitsFrom(params));
    EXPECT_EQ(inputLimits().textFileBytes(), std::uint64_t{2} << 20);
    EXPECT_EQ(inputLimits().cloudPoints, 5000);
    EXPECT_EQ(PcdRequirements{}.maxPoints, 5000u);  // a reader's defaults are the limits in force
}

TEST_F(InputLimitsTest, JsonIsTakenUpToTheDepthLimitAndRefusedDeeper) {
    EXPECT_EQ(jsonRefusal(nestedArrays(8), 8), "");
    EXPECT_EQ(jsonRefusal(nestedArrays(9), 8),
              "nested more than 8 levels deep (io.limits.json_depth)");
    EXPECT_EQ(jsonRefusal(R"({"a": {"b": [1, 2, {"c": 3}]}})", 4), "");
    EXPECT_THAT(jsonRefusal(R"({"a": {"b": [1, 2, {"c": {}}]}})", 4), HasSubstr("more than 4"));
    EXPECT_THAT(jsonRefusal("{\"a\": ", 8), HasSubstr("parse error"));
    EXPECT_THAT(jsonRefusal("1e400", 8), HasSubstr("number overflow"));
}

TEST_F(InputLimitsTest, JsonNested80000LevelsIsRefusedWithoutBuildingIt) {
    EXPECT_THAT(jsonRefusal(nestedArrays(80000), inputLimits().jsonDepth),
                HasSubstr("nested more than 64 levels"));
}

TEST_F(InputLimitsTest, TheLimitsInForceApplyToEveryReader) {
    ParameterSet params;
    params.set(param::io_limits_text_file_mib, 1);
    params.set(param::io_limits_mesh_file_mib, 1);
    params.set(param::io_limits_pcd_file_mib, 1);
    params.set(param::io_limits_json_depth, 4);
    setInputLimits(inputLimitsFrom(params));

    const fs::path text = sparseFile("big.json", "{", 2);
    const fs::path mesh = sparseFile("big.ply", "ply\n", 2);
    const fs::path pcd = sparseFile("big.pcd", "# .PCD v0.7\n", 2);
    EXPECT_EQ(messageOf<WholeFileError>([&] { readWholeFile(text); }),
              "too large (2 MiB; the limit is 1 MiB)");
    EXPECT_THAT(messageOf<SceneError>([&] { loadMeshFile(mesh.string()); }),
                HasSubstr("larger than the 1 MiB a mesh may have (io.limits.mesh_file_mib)"));
    EXPECT_THAT(messageOf<PcdError>([&] { readPcdChecked(pcd.string(), {}); }),
                HasSubstr("the limit is 1 MiB: io.limits.pcd_file_mib"));
    EXPECT_THAT(messageOf<ParameterError>([] {
                    ParameterSet::fromJson(R"({"schema": 1, "parameters": {"a": [[[[1]]]]}})");
                }),
                HasSubstr("nested more than 4 levels deep"));
}

}  // namespace
}  // namespace lasergrasp::core
