#include "vision/LockTracker.h"

#include <cstdio>

namespace lasergrasp::core {

namespace {

float iou(const cv::Rect2f& a, const cv::Rect2f& b) {
    const float inter = (a & b).area();
    const float uni = a.area() + b.area() - inter;
    return uni > 0.0f ? inter / uni : 0.0f;
}

bool contains(const cv::Rect2f& outer, const cv::Rect2f& inner, float margin) {
    return inner.x >= outer.x - margin && inner.y >= outer.y - margin &&
           inner.x + inner.width <= outer.x + outer.width + margin &&
           inner.y + inner.height <= outer.y + outer.height + margin;
}

std::string scored(const Detection& d) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%s %.2f", d.label().c_str(), d.score);
    return buffer;
}

}  // namespace

std::string lockEventName(LockEvent event) {
    switch (event) {
        case LockEvent::Locked:
            return "locked";
        case LockEvent::Unlocked:
            return "unlocked";
        case LockEvent::LaserLost:
            return "laser lost";
        case LockEvent::LaserFound:
            return "laser found";
    }
    return "?";
}

std::optional<Detection> objectUnderLaser(const Detections& detections, float marginPx) {
    if (!detections.laser) return std::nullopt;
    const Detection* best = nullptr;
    for (const auto& object : detections.objects) {
        if (!contains(object.box, detections.laser->box, marginPx)) continue;
        const bool better =
            !best || (object.holdsLaser && !best->holdsLaser) ||
            (object.holdsLaser == best->holdsLaser && object.box.area() < best->box.area());
        if (better) best = &object;
    }
    return best ? std::optional<Detection>(*best) : std::nullopt;
}

LockTracker::LockTracker(const ParameterSet& params)
    : lockFrames_(params.get(param::vision_lock_dwell_frames)),
      releaseFrames_(params.get(param::vision_lock_release_frames)),
      marginPx_(static_cast<float>(params.get(param::vision_lock_margin_px))),
      holdMarginPx_(static_cast<float>(params.get(param::vision_lock_hold_margin_px))),
      minIou_(static_cast<float>(params.get(param::vision_lock_same_object_iou))) {
    state_.dwellNeeded = lockFrames_;
}

void LockTracker::reset() {
    state_ = LockState();
    state_.dwellNeeded = lockFrames_;
    laserSeen_ = false;
}

bool LockTracker::sameObject(const Detection& a, const Detection& b) const {
    return a.kind == b.kind && iou(a.box, b.box) >= minIou_;
}

const LockState& LockTracker::update(const Detections& detections) {
    state_.events.clear();
    const bool laserNow = detections.laser.has_value();
    if (laserSeen_ != laserNow) {
        state_.events.push_back(laserNow ? LockEvent::LaserFound : LockEvent::LaserLost);
        laserSeen_ = laserNow;
    }
    const std::optional<Detection> candidate = objectUnderLaser(detections, marginPx_);
    if (state_.locked) {
        updateLocked(candidate, detections);
    } else {
        updateUnlocked(candidate);
    }
    state_.candidate = candidate;
    state_.status = describe(detections);
    return state_;
}

bool LockTracker::dwelt(const std::optional<Detection>& candidate) {
    const bool continues =
        candidate && state_.candidate && sameObject(*candidate, *state_.candidate);
    state_.dwell = candidate ? (continues ? state_.dwell + 1 : 1) : 0;
    return candidate && state_.dwell >= lockFrames_;
}

void LockTracker::updateUnlocked(const std::optional<Detection>& candidate) {
    if (dwelt(candidate)) {
        state_.locked = true;
        state_.target = candidate;
        state_.misses = 0;
        state_.events.push_back(LockEvent::Locked);
    }
}

void LockTracker::updateLocked(const std::optional<Detection>& candidate,
                               const Detections& detections) {
    if (candidate && sameObject(*candidate, *state_.target)) {
        state_.target = candidate;
        state_.misses = 0;
        state_.dwell = 0;
        return;
    }
    if (!candidate) {
        if (const auto held = targetHoldingLaser(detections)) {
            state_.target = held;
            state_.misses = 0;
            state_.dwell = 0;
            return;
        }
    }
    // The laser held on another object for the dwell moves the lock there at once, rather than
    // releasing the old object first and then dwelling again.
    if (dwelt(candidate)) {
        state_.target = candidate;
        state_.misses = 0;
        state_.events.push_back(LockEvent::Unlocked);
        state_.events.push_back(LockEvent::Locked);
        return;
    }
    // Follow the locked object's box while the laser is away, so the frame stays on it.
    for (const auto& object : detections.objects) {
        if (sameObject(object, *state_.target)) {
            state_.target = object;
            break;
        }
    }
    if (++state_.misses >= releaseFrames_) {
        state_.locked = false;
        state_.target.reset();
        state_.events.push_back(LockEvent::Unlocked);
    }
}

std::optional<Detection> LockTracker::targetHoldingLaser(const Detections& detections) const {
    if (!detections.laser) return std::nullopt;
    for (const auto& object : detections.objects) {
        if (sameObject(object, *state_.target) &&
            contains(object.box, detections.laser->box, marginPx_ + holdMarginPx_)) {
            return object;
        }
    }
    return std::nullopt;
}

std::string LockTracker::describe(const Detections& detections) const {
    if (state_.locked) {
        std::string s = "locked: " + scored(*state_.target);
        if (state_.misses > 0) {
            s += detections.laser ? " (laser elsewhere " : " (no laser ";
            s += std::to_string(state_.misses) + "/" + std::to_string(releaseFrames_) + ")";
        }
        return s;
    }
    if (!detections.laser) return "no laser";
    if (!state_.candidate) return "laser on the table";
    return "locking: " + state_.candidate->label() + " " + std::to_string(state_.dwell) + "/" +
           std::to_string(lockFrames_);
}

}  // namespace lasergrasp::core
