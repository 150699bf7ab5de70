#include "vision/TemporalPrior.h"

namespace lasergrasp::core {

TemporalPrior::Settings TemporalPrior::Settings::fromParameters(const ParameterSet& params) {
    Settings s;
    s.enabled = params.get(param::vision_laser_prior_enabled);
    s.radiusPx = params.get(param::vision_laser_prior_radius_px);
    s.bonus = params.get(param::vision_laser_prior_bonus);
    s.frames = params.get(param::vision_laser_prior_frames);
    return s;
}

bool TemporalPrior::near(const cv::Point2f& p) const {
    return last_ && cv::norm(p - *last_) <= settings_.radiusPx;
}

void TemporalPrior::found(const cv::Point2f& p) {
    last_ = p;
    misses_ = 0;
}

void TemporalPrior::missed() {
    if (last_ && ++misses_ >= settings_.frames) last_.reset();
}

void TemporalPrior::reset() {
    last_.reset();
    misses_ = 0;
}

}  // namespace lasergrasp::core
