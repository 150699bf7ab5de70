#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "arm/ArmDriver.h"
#include "grasp/GraspResult.h"
#include "params/ParameterTable.h"
#include "runtime/FrameResult.h"

namespace lasergrasp::core {

/// The template libraries a pose stage matches against, and why others did not load.
struct TemplateLibraries {
    std::vector<std::shared_ptr<const TemplateLibrary>> loaded;
    std::vector<std::string> errors;  ///< one message per library that failed to load
};

/// The per-frame pipeline as the worker sees it. process() may throw: the worker turns the
/// exception into an error result and goes on with the next frame.
class FrameProcessor {
public:
    virtual ~FrameProcessor() = default;
    /// Runs every stage on one frame. Called on the worker thread only.
    virtual FrameResult process(const FramePtr& frame) = 0;
    /// Takes new parameter values. Called on the worker thread only, between frames.
    virtual void setParameters(const ParameterSet& /*params*/) {}
    /// The pose stage's libraries; none for a processor without a pose stage. Worker thread only.
    virtual TemplateLibraries templateLibraries() const { return {}; }
    /// Adds a freshly captured library to the pose stage, replacing one of the same name.
    /// Throws std::logic_error for a processor without a pose stage. Worker thread only.
    virtual void addTemplateLibrary(std::shared_ptr<const TemplateLibrary> /*library*/) {
        throw std::logic_error("this pipeline has no pose stage to add a template library to");
    }

    // The arm (issue 6). Worker thread only; each throws std::logic_error for a processor
    // without an arm, and std::runtime_error with a message for the user when the request
    // cannot be done now ("no object locked", "the arm is executing a grasp").

    /// Moves the hand by one jog step (refused while a grasp is executing).
    virtual void jogArm(const JogCommand& /*command*/) {
        throw std::logic_error("this pipeline has no arm to jog");
    }
    /// Stores the hand's pose relative to the locked object's initial-template frame as the
    /// taught grasp of its library, on disk; returns what was done ("taught grasp saved for
    /// 'cup' in DIR").
    virtual std::string teachGrasp() {
        throw std::logic_error("this pipeline has no arm to teach");
    }
    /// Starts executing the current feasible plan (pre-grasp, approach, close, lift).
    virtual void executeGrasp() { throw std::logic_error("this pipeline has no arm to execute"); }
    /// Halts the arm at once, whatever it is doing (never throws).
    virtual void stopArm() {}
    /// The E-stop: halts the arm at once from any thread, also while process() or a command
    /// runs on the worker thread, however long it takes. Never blocks, never throws; a running
    /// grasp ends Stopped at the next frame, saying stopMessage(cause). No effect for a
    /// processor without an arm.
    virtual void emergencyStop(StopCause /*cause*/) {}
    /// Whether the arm was moving at the end of the last frame or command: the watchdogs guard
    /// only a moving arm. Any thread.
    virtual bool armMoving() const { return false; }
};

}  // namespace lasergrasp::core
