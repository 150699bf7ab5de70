#include "ui/MetaTypes.h"

namespace lasergrasp::ui {

void registerMetaTypes() {
    qRegisterMetaType<DisplayResult>("lasergrasp::ui::DisplayResult");
    qRegisterMetaType<core::FrameResultPtr>("lasergrasp::core::FrameResultPtr");
    qRegisterMetaType<core::MessageLevel>("lasergrasp::core::MessageLevel");
    qRegisterMetaType<core::ParameterSet>("lasergrasp::core::ParameterSet");
}

}  // namespace lasergrasp::ui
