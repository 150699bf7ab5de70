#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include <pcl/PCLPointCloud2.h>

#include "common/InputLimits.h"

namespace lasergrasp::core {

/// A PCD file that cannot be read; what() names the file and the problem.
class PcdError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// What a caller needs of a PCD file besides float x, y, z and at least one point.
struct PcdRequirements {
    bool rgb = false;              ///< an rgb or rgba field
    bool allowCompressed = false;  ///< binary_compressed data (its sizes are checked by PCL only)
    /// Larger files are refused before they are read (io.limits.pcd_file_mib).
    std::uint64_t maxFileBytes = inputLimits().pcdFileBytes();
    /// Headers announcing more points are refused before anything is allocated for them
    /// (io.limits.cloud_points).
    std::uint64_t maxPoints = std::uint64_t(inputLimits().cloudPoints);
    /// Headers announcing a larger cloud (points x the SIZE x COUNT of its fields) are refused
    /// before PCL's header reader allocates and zero-fills it: a 4K organized x, y, z, rgb cloud
    /// takes 130 MB, but one field with COUNT 10^9 makes a point take gigabytes
    /// (io.limits.cloud_mib).
    std::uint64_t maxCloudBytes = inputLimits().cloudBytes();
};

/// Reads a PCD file (ASCII or binary) after checking every size PCL's body reader relies on:
/// PCL 1.13 accepts garbage bytes as a header and then crashes or hangs reading the body, and
/// its header reader allocates whatever the header announces, so the announced points are
/// checked against the file and `need` before PCL sees the header.
/// Requires float x, y, z fields, at least one point, and what `need` says.
/// Throws PcdError ("<file>: file not found", "<file>: not a readable PCD file ...").
pcl::PCLPointCloud2 readPcdChecked(const std::string& file, const PcdRequirements& need);

}  // namespace lasergrasp::core
