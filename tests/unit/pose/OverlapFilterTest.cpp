#include <cmath>
#include <limits>
#include <set>
#include <utility>

#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pose/OverlapFilter.h"

using namespace lasergrasp::core;

namespace {

pcl::PointXYZRGB point(float x, float y, float z) {
    pcl::PointXYZRGB p;
    p.x = x;
    p.y = y;
    p.z = z;
    return p;
}

/// An 11 x 7 grid, 1 cm apart, x in [0, 10] cm and y in [0, 6] cm, at varying depth, with NaN
/// points in between that must neither widen the box nor come through.
CloudXYZRGB gridCloud() {
    CloudXYZRGB c;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (int j = 0; j <= 6; ++j) {
        for (int i = 0; i <= 10; ++i) {
            c.push_back(point(0.01f * float(i), 0.01f * float(j), 0.7f + 0.003f * float(i * j)));
            if ((i + j) % 4 == 0) c.push_back(point(nan, 1.0f, 0.7f));
        }
    }
    c.push_back(point(std::numeric_limits<float>::infinity(), 0.0f, 0.7f));
    c.is_dense = true;  // a lying flag must not let NaN through
    return c;
}

/// The grid positions (cm) of the points of `c`.
std::set<std::pair<int, int>> cells(const CloudXYZRGB& c) {
    std::set<std::pair<int, int>> out;
    for (const auto& p : c.points)
        out.emplace(int(std::lround(p.x * 100)), int(std::lround(p.y * 100)));
    return out;
}

}  // namespace

TEST(OverlapFilterTest, RangeFromTheNumberOfTemplates) {
    const OverlapRange k6 = overlapRange(6);
    EXPECT_TRUE(k6.valid);
    EXPECT_DOUBLE_EQ(k6.min, 1.0 / 3.0);
    EXPECT_DOUBLE_EQ(k6.max, 2.0 / 3.0);
    const OverlapRange k9 = overlapRange(9);
    EXPECT_TRUE(k9.valid);
    EXPECT_DOUBLE_EQ(k9.min, 1.0 / 3.0);
    EXPECT_DOUBLE_EQ(k9.max, 7.0 / 9.0);
    EXPECT_DOUBLE_EQ(overlapRange(4).max, 0.5);
    for (int k : {3, 2, 1, 0, -6}) EXPECT_FALSE(overlapRange(k).valid) << "k = " << k;
}

TEST(OverlapFilterTest, FractionIsClampedIntoTheRange) {
    EXPECT_DOUBLE_EQ(clampOverlapFraction(0.9, 6), 2.0 / 3.0);
    EXPECT_DOUBLE_EQ(clampOverlapFraction(0.9, 9), 7.0 / 9.0);
    EXPECT_DOUBLE_EQ(clampOverlapFraction(0.1, 9), 1.0 / 3.0);
    EXPECT_DOUBLE_EQ(clampOverlapFraction(0.5, 6), 0.5);
    EXPECT_DOUBLE_EQ(clampOverlapFraction(0.5, 3), 1.0) << "no range: the filter keeps all";
    EXPECT_DOUBLE_EQ(clampOverlapFraction(std::nan(""), 6), 1.0);
}

TEST(OverlapFilterTest, KeepsExactlyTheCentralBox) {
    // f = 0.5: x box [2.5, 7.5] cm, y box [1.5, 4.5] cm, depth ignored.
    const auto kept = overlapFilter(gridCloud(), 0.5);
    ASSERT_TRUE(kept);
    std::set<std::pair<int, int>> expected;
    for (int i = 3; i <= 7; ++i) {
        for (int j = 2; j <= 4; ++j) expected.emplace(i, j);
    }
    EXPECT_EQ(kept->size(), expected.size());
    EXPECT_EQ(cells(*kept), expected);
    EXPECT_TRUE(kept->is_dense);

    // f = 0.85: x box [0.75, 9.25] cm, y box [0.45, 5.55] cm.
    const auto wider = overlapFilter(gridCloud(), 0.85);
    std::set<std::pair<int, int>> widerExpected;
    for (int i = 1; i <= 9; ++i) {
        for (int j = 1; j <= 5; ++j) widerExpected.emplace(i, j);
    }
    EXPECT_EQ(cells(*wider), widerExpected);

    const auto all = overlapFilter(gridCloud(), 1.0);
    EXPECT_EQ(all->size(), 77u) << "f = 1 keeps every finite point";
    EXPECT_EQ(overlapFilter(gridCloud(), 7.0)->size(), 77u) << "f above 1 is clamped to 1";
}

TEST(OverlapFilterTest, BadInputGivesAnEmptyCloud) {
    EXPECT_TRUE(overlapFilter(CloudXYZRGB(), 0.5)->empty());
    CloudXYZRGB allNan;
    for (int i = 0; i < 10; ++i) allNan.push_back(point(std::nanf(""), 0.0f, 0.7f));
    EXPECT_TRUE(overlapFilter(allNan, 0.5)->empty());
    EXPECT_TRUE(overlapFilter(gridCloud(), std::nan(""))->empty());
    CloudXYZRGB one;
    one.push_back(point(0.1f, 0.2f, 0.7f));
    EXPECT_EQ(overlapFilter(one, 0.5)->size(), 1u) << "a single point is its own centre";
}
