#pragma once

#include <QMetaType>

#include "params/ParameterTable.h"
#include "runtime/Worker.h"
#include "ui/DisplayResult.h"

// Values that travel in signals; queued (cross-thread) signals need them registered.
Q_DECLARE_METATYPE(lasergrasp::ui::DisplayResult)
Q_DECLARE_METATYPE(lasergrasp::core::FrameResultPtr)
Q_DECLARE_METATYPE(lasergrasp::core::MessageLevel)
Q_DECLARE_METATYPE(lasergrasp::core::ParameterSet)

namespace lasergrasp::ui {

/// Registers the types above with Qt's meta-type system; idempotent, call before connecting.
void registerMetaTypes();

}  // namespace lasergrasp::ui
