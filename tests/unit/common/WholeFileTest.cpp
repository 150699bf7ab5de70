#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <sys/stat.h>

#include "common/InputLimits.h"
#include "common/WholeFile.h"

namespace lasergrasp::core {
namespace {

namespace fs = std::filesystem;

class WholeFileTest : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("lasergrasp-whole-file-" +
                std::to_string(::testing::UnitTest::GetInstance()->current_test_info()->line()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    /// readWholeFile's refusal of `path`, or "" when it read the file; by default within the
    /// text file limit in force.
    static std::string refusal(const fs::path& path,
                               std::uintmax_t maxBytes = inputLimits().textFileBytes()) {
        try {
            readWholeFile(path, maxBytes);
        } catch (const WholeFileError& e) {
            return e.what();
        }
        return "";
    }

    fs::path dir_;
};

TEST_F(WholeFileTest, ReadsAFileUpToTheLimitWhole) {
    std::ofstream(dir_ / "ten.txt") << "0123456789";
    EXPECT_EQ(readWholeFile(dir_ / "ten.txt", 10), "0123456789");
    std::ofstream(dir_ / "empty.txt");
    EXPECT_EQ(readWholeFile(dir_ / "empty.txt"), "");
}

TEST_F(WholeFileTest, RefusesAFileOverTheLimitBeforeReadingIt) {
    std::ofstream(dir_ / "big.txt") << "0123456789";
    EXPECT_EQ(refusal(dir_ / "big.txt", 9), "too large (0 MiB; the limit is 0 MiB)");
    fs::resize_file(dir_ / "big.txt", std::uintmax_t{3} << 30);  // sparse: no disk
    EXPECT_EQ(refusal(dir_ / "big.txt"), "too large (3072 MiB; the limit is 64 MiB)");
}

TEST_F(WholeFileTest, RefusesWhatIsNoRegularFileSayingWhatItIs) {
    EXPECT_EQ(refusal(dir_ / "missing.txt"), "missing");
    EXPECT_EQ(refusal(dir_), "a folder, not a file");
    ASSERT_EQ(mkfifo((dir_ / "fifo").c_str(), 0600), 0);  // opening it would wait for a writer
    EXPECT_EQ(refusal(dir_ / "fifo"), "a FIFO, not a file");
    EXPECT_EQ(refusal("/dev/null"), "a device, not a file");
    fs::create_symlink(dir_ / "loop", dir_ / "loop");
    EXPECT_EQ(refusal(dir_ / "loop"), "cannot be read (Too many levels of symbolic links)");
}

}  // namespace
}  // namespace lasergrasp::core
