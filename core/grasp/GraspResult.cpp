#include "grasp/GraspResult.h"

namespace lasergrasp::core {

std::string graspPhaseName(GraspPhase phase) {
    switch (phase) {
        case GraspPhase::Idle:
            return "idle";
        case GraspPhase::ToPregrasp:
            return "to pre-grasp";
        case GraspPhase::Approach:
            return "approach";
        case GraspPhase::Close:
            return "close";
        case GraspPhase::Lift:
            return "lift";
        case GraspPhase::Done:
            return "done";
        case GraspPhase::Failed:
            return "failed";
        case GraspPhase::Aborted:
            return "aborted";
        case GraspPhase::Stopped:
            return "stopped";
    }
    return "?";
}

}  // namespace lasergrasp::core
