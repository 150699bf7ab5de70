#include <gtest/gtest.h>

#include "common/ObjectKind.h"
#include "common/Percentiles.h"

using namespace lasergrasp::core;

TEST(Percentiles, InterpolatesBetweenOrderStatistics) {
    EXPECT_DOUBLE_EQ(percentile({3.0, 1.0, 2.0}, 50), 2.0);
    EXPECT_DOUBLE_EQ(percentile({1.0, 2.0, 3.0, 4.0}, 50), 2.5);
    EXPECT_DOUBLE_EQ(percentile({1.0, 2.0, 3.0, 4.0, 5.0}, 95), 4.8);
    EXPECT_DOUBLE_EQ(percentile({7.0}, 95), 7.0);
    EXPECT_DOUBLE_EQ(percentile({}, 50), 0.0);
}

TEST(ObjectKind, NamesRoundTripForAllEightKinds) {
    for (ObjectKind kind : kAllObjectKinds) {
        const auto back = kindFromName(kindName(kind));
        ASSERT_TRUE(back.has_value()) << kindName(kind);
        EXPECT_EQ(*back, kind);
    }
    EXPECT_EQ(kindName(ObjectKind::Spoon), "spoon");
    EXPECT_FALSE(kindFromName("knife").has_value());
    EXPECT_FALSE(kindFromName("Cup").has_value());  // names are lower case
}
