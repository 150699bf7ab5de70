#pragma once

#include <stdexcept>

namespace lasergrasp::core {

/// A source that cannot be opened or read; what() names the file or device and what is wrong.
class SourceError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace lasergrasp::core
