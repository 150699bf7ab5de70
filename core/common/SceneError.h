#pragma once

#include <stdexcept>
#include <string>

namespace lasergrasp::core {

/// A scene or mesh file that cannot be used; the message names the file and the problem.
class SceneError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace lasergrasp::core
