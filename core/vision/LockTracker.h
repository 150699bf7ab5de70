#pragma once

#include <optional>
#include <string>
#include <vector>

#include "params/ParameterTable.h"
#include "vision/Detection.h"

namespace lasergrasp::core {

/// Something that happened to the lock in one frame.
enum class LockEvent { Locked, Unlocked, LaserLost, LaserFound };

/// Name of an event for the log ("locked", ...).
std::string lockEventName(LockEvent event);

/// The lock after one frame: which object the user has chosen, and what is happening.
struct LockState {
    bool locked = false;
    std::optional<Detection> target;     ///< the locked object's box (while locked)
    std::optional<Detection> candidate;  ///< the object under the laser this frame, if any
    int dwell = 0;        ///< consecutive frames the candidate has been under the laser
    int dwellNeeded = 1;  ///< frames it must stay there to lock (vision.lock.dwell_frames)
    int misses = 0;       ///< consecutive frames the locked object has not been under the laser
    std::vector<LockEvent> events;  ///< what changed in this frame
    std::string
        status;  ///< "no laser", "laser on the table", "locking: cup 2/3", "locked: cup 0.93"
};

/// The paper's lock rule with hysteresis: an object is locked when the laser box lies inside
/// its box for N consecutive frames, and released after M frames without it; N frames on
/// another object move the lock there. Among nested or overlapping boxes that contain the
/// laser, the smallest wins. The locked object holds the laser within a wider margin than it
/// takes to lock (vision.lock.hold_margin_px more), so that a dot resting on its edge, where
/// the detector's sub-pixel noise would toggle a single margin, keeps one state.
class LockTracker {
public:
    /// Reads vision.lock.* from the parameter set.
    explicit LockTracker(const ParameterSet& params = ParameterSet());

    /// Advances the state machine by one frame of detections.
    const LockState& update(const Detections& detections);
    const LockState& state() const { return state_; }
    /// Forgets the lock (e.g. after the scene changed).
    void reset();

private:
    bool sameObject(const Detection& a, const Detection& b) const;
    /// Counts the frames the same candidate has been under the laser; true once it dwelt.
    bool dwelt(const std::optional<Detection>& candidate);
    void updateUnlocked(const std::optional<Detection>& candidate);
    void updateLocked(const std::optional<Detection>& candidate, const Detections& detections);
    /// The locked object's box this frame if it holds the laser within the wider hold margin.
    std::optional<Detection> targetHoldingLaser(const Detections& detections) const;
    std::string describe(const Detections& detections) const;

    int lockFrames_;
    int releaseFrames_;
    float marginPx_;
    float holdMarginPx_;
    float minIou_;
    LockState state_;
    bool laserSeen_ = false;
};

/// The object box that contains the laser box (grown by `marginPx`), if any: of several, one
/// whose own points hold the dot (Detection::holdsLaser), else the smallest (the paper's rule).
std::optional<Detection> objectUnderLaser(const Detections& detections, float marginPx);

}  // namespace lasergrasp::core
