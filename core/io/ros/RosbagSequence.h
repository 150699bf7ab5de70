#pragma once

#include <memory>

#include "io/FrameSequence.h"
#include "io/SourceUri.h"

namespace lasergrasp::core {

/// `rosbag:FILE[?rgb=TOPIC&depth=TOPIC&info=TOPIC]`: a ROS 1 bag of sensor_msgs/Image (colour
/// rgb8, bgr8, rgba8, bgra8, mono8; depth 16UC1 in mm or 32FC1 in m), CompressedImage (JPEG or
/// PNG colour; image_transport's "16UC1; compressedDepth png") and CameraInfo. Topics not
/// given are found by type and encoding, raw before compressed. Each colour image is paired with
/// the depth image nearest in time (header stamps, else bag time) within 20 ms; without a depth
/// topic the frames are colour only. Needs a CameraInfo (or ?fx=..&fy=..&cx=..&cy=..) when there
/// is depth.
class RosbagSequence : public FrameSequence {
public:
    /// Throws SourceError naming the file: not a bag, no image topics, a topic it lacks.
    explicit RosbagSequence(const SourceUri& uri);
    ~RosbagSequence() override;

    std::string name() const override;
    std::size_t size() const override;
    double timestampS(std::size_t index) const override;
    bool hasDepth() const override;
    std::optional<Frame> read(std::size_t index) override;

private:
    struct Bag;  ///< the rosbag objects, kept out of this header (ROS headers are optional)
    std::unique_ptr<Bag> bag_;
};

}  // namespace lasergrasp::core
