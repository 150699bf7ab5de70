#pragma once

#include <functional>
#include <optional>
#include <string>

#include "params/ParameterTable.h"

namespace lasergrasp::core {

/// What `lasergrasp-cli report` runs: every benchmark at one size.
struct ResultsReportOptions {
    bool quick = false;  ///< a few minutes in all; false: the full size (about an hour)
    /// Lines stamped at the top (commit, machine, load, date): the caller knows them.
    std::string stamp;
    std::string mosdDir;    ///< mOSD scenes for the segmentation; empty: left out, and said so
    std::string mosdLabel;  ///< how the page names that folder ("../shared/data/mosd/learn")
    std::string laserPhotoLabels;  ///< resources/labels/laser-photos.csv; empty: left out
    std::string sharedDataDir;     ///< where those labels' photos are
};

/// docs/results.md and its headline table (the strict figures, one row each).
struct ResultsReport {
    std::string markdown;  ///< the whole page, headline table included
    std::string headline;  ///< the headline table alone, for the README
};

/// `document` with what stands between its "<!-- headline:begin -->" and
/// "<!-- headline:end -->" lines replaced by `table`; nullopt when it has no such markers.
std::optional<std::string> withHeadline(const std::string& document, const std::string& table);

/// Runs detection (the parameters' camera and a random one), the real laser photos,
/// segmentation, pose, grasp and live-loop benchmarks at the chosen size and
/// writes their figures as markdown, strict figures first and forgiving ones named as such.
/// `progress` is told which benchmark starts. Throws std::runtime_error when one fails.
ResultsReport runResultsReport(const ResultsReportOptions& options, const ParameterSet& params,
                               const std::function<void(const std::string&)>& progress = {});

}  // namespace lasergrasp::core
