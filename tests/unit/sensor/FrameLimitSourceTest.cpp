#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "sensor/FrameLimitSource.h"

namespace lasergrasp::core {
namespace {

/// Delivers `good` frames, then fails with an error.
class FailingSource : public FrameSource {
public:
    explicit FailingSource(int good) : good_(good) {}
    std::string name() const override { return "failing"; }
    std::optional<Frame> grab() override {
        if (good_-- > 0) return Frame{};
        error_ = "frame.png: not an image OpenCV can read";
        return std::nullopt;
    }
    std::string lastError() const override { return error_; }

private:
    int good_;
    std::string error_;
};

TEST(FrameLimitSource, SaysTheInnerErrorEvenOnTheLastFrameAllowed) {
    FrameLimitSource source(std::make_unique<FailingSource>(1), 2);
    EXPECT_TRUE(source.grab());
    EXPECT_FALSE(source.grab());  // the second and last frame allowed: the inner source failed
    EXPECT_EQ(source.lastError(), "frame.png: not an image OpenCV can read");
}

TEST(FrameLimitSource, AnEndByTheLimitIsNoError) {
    FrameLimitSource source(std::make_unique<FailingSource>(5), 1);
    EXPECT_TRUE(source.grab());
    EXPECT_FALSE(source.grab());
    EXPECT_EQ(source.lastError(), "");
}

}  // namespace
}  // namespace lasergrasp::core
