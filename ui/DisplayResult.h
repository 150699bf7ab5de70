#pragma once

#include <QImage>

#include "runtime/FrameResult.h"

namespace lasergrasp::ui {

/// One pipeline result as the GUI draws it: the immutable core result plus its colour images,
/// already converted to a QImage that owns its pixels (deep copy made on the worker thread, so
/// the GUI thread never reads a cv::Mat and never converts).
struct DisplayResult {
    core::FrameResultPtr result;
    QImage image;         ///< RGB32 copy of result->frame->color; null when the frame had none
    QImage preprocessed;  ///< RGB32 copy of result->preprocessed; null when it is empty
};

}  // namespace lasergrasp::ui
