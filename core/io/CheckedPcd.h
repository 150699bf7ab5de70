#pragma once

#include <stdexcept>
#include <string>

#include <pcl/PCLPointCloud2.h>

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
};

/// Reads a PCD file (ASCII or binary) after checking every size PCL's body reader relies on:
/// PCL 1.13 accepts garbage bytes as a header and then crashes or hangs reading the body.
/// Requires float x, y, z fields, at least one point, and what `need` says.
/// Throws PcdError ("<file>: file not found", "<file>: not a readable PCD file ...").
pcl::PCLPointCloud2 readPcdChecked(const std::string& file, const PcdRequirements& need);

}  // namespace lasergrasp::core
