#include <gtest/gtest.h>

#include "eval/ResultsReport.h"

using namespace lasergrasp::core;

TEST(ResultsReport, TheHeadlineTableReplacesWhatStandsBetweenTheMarkers) {
    const std::string readme =
        "# Title\n<!-- headline:begin -->\n| old | table |\n<!-- headline:end -->\nmore\n";
    const auto updated = withHeadline(readme, "| new |\n");
    ASSERT_TRUE(updated.has_value());
    EXPECT_EQ(*updated, "# Title\n<!-- headline:begin -->\n| new |\n<!-- headline:end -->\nmore\n");
    // Written again, the same table gives the same file.
    EXPECT_EQ(withHeadline(*updated, "| new |\n"), updated);
}

TEST(ResultsReport, ADocumentWithoutBothMarkersIsLeftAlone) {
    EXPECT_FALSE(withHeadline("# Title\n", "| t |\n").has_value());
    EXPECT_FALSE(withHeadline("<!-- headline:end --> <!-- headline:begin -->", "| t |\n"));
    EXPECT_FALSE(withHeadline("<!-- headline:begin -->", "| t |\n"));
}
