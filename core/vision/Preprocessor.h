#pragma once

#include <opencv2/core.hpp>

#include "params/ParameterTable.h"

namespace lasergrasp::core {

/// The paper's image pre-processing (section 2.1): a median filter against salt-and-pepper
/// noise, then a saturation lift of weakly reflective pixels (0 < S < S_max gets S += boost)
/// in HSV, so that dull object colours survive next to strong reflections.
class Preprocessor {
public:
    /// Reads vision.preprocess.* from the parameter set.
    explicit Preprocessor(const ParameterSet& params = ParameterSet());

    /// The pre-processed copy of a BGR image (the input is not changed).
    cv::Mat apply(const cv::Mat& bgr) const;

private:
    bool medianEnabled_;
    int medianKernel_;
    bool saturationEnabled_;
    cv::Mat saturationLut_;  ///< 256-entry lookup table for the S channel
};

}  // namespace lasergrasp::core
