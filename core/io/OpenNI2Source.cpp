#include "io/OpenNI2Source.h"

#include <chrono>
#include <cmath>
#include <cstring>

#include <OpenNI.h>
#include <opencv2/imgproc.hpp>

#include "io/DepthImage.h"
#include "io/SourceError.h"

namespace lasergrasp::core {

namespace {

/// OpenNI2's process-wide start; its error text when it fails.
void initialiseOpenNI2() {
    if (openni::OpenNI::initialize() != openni::STATUS_OK) {
        throw SourceError(std::string("OpenNI2 cannot start: ") +
                          openni::OpenNI::getExtendedError());
    }
}

/// Picks the 640x480 30 Hz mode of `format` when the sensor has it.
void chooseMode(openni::VideoStream& stream, openni::PixelFormat format) {
    const openni::SensorInfo& info = stream.getSensorInfo();
    const auto& modes = info.getSupportedVideoModes();
    for (int i = 0; i < modes.getSize(); ++i) {
        if (modes[i].getResolutionX() == 640 && modes[i].getResolutionY() == 480 &&
            modes[i].getFps() == 30 && modes[i].getPixelFormat() == format) {
            stream.setVideoMode(modes[i]);
            return;
        }
    }
}

}  // namespace

std::vector<CameraDevice> listOpenNI2Devices() {
    initialiseOpenNI2();
    openni::Array<openni::DeviceInfo> list;
    openni::OpenNI::enumerateDevices(&list);
    std::vector<CameraDevice> devices;
    for (int i = 0; i < list.getSize(); ++i) {
        devices.push_back(
            {list[i].getUri(), std::string(list[i].getVendor()) + " " + list[i].getName()});
    }
    return devices;
}

struct OpenNI2Source::Streams {
    openni::Device device;
    openni::VideoStream depth;
    openni::VideoStream color;
};

OpenNI2Source::OpenNI2Source(const std::string& uri) : streams_(std::make_unique<Streams>()) {
    if (uri.empty() && listOpenNI2Devices().empty()) {
        throw SourceError("openni2: no camera connected (lasergrasp-cli devices lists them)");
    }
    initialiseOpenNI2();
    const std::string what = uri.empty() ? "the first camera" : uri;
    if (streams_->device.open(uri.empty() ? openni::ANY_DEVICE : uri.c_str()) !=
        openni::STATUS_OK) {
        throw SourceError("openni2: " + what +
                          " failed to open: " + openni::OpenNI::getExtendedError());
    }
    auto& device = streams_->device;
    if (streams_->depth.create(device, openni::SENSOR_DEPTH) != openni::STATUS_OK ||
        streams_->color.create(device, openni::SENSOR_COLOR) != openni::STATUS_OK) {
        throw SourceError("openni2: " + what + " has no colour and depth streams: " +
                          openni::OpenNI::getExtendedError());
    }
    chooseMode(streams_->depth, openni::PIXEL_FORMAT_DEPTH_1_MM);
    chooseMode(streams_->color, openni::PIXEL_FORMAT_RGB888);
    if (device.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR)) {
        device.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR);
    }
    device.setDepthColorSyncEnabled(true);  // ignored by devices without hardware sync
    if (streams_->depth.start() != openni::STATUS_OK ||
        streams_->color.start() != openni::STATUS_OK) {
        throw SourceError("openni2: " + what +
                          " streams do not start: " + openni::OpenNI::getExtendedError());
    }
    name_ = "openni2: " + std::string(device.getDeviceInfo().getName()) + " " +
            device.getDeviceInfo().getUri();
}

OpenNI2Source::~OpenNI2Source() {
    streams_->depth.stop();
    streams_->color.stop();
    streams_->depth.destroy();
    streams_->color.destroy();
    streams_->device.close();
}

SourceInfo OpenNI2Source::info() const {
    SourceInfo i;
    i.name = name_;
    i.rateHz = 30.0;
    return i;
}

std::optional<Frame> OpenNI2Source::grab() {
    openni::VideoFrameRef depth, color;
    openni::VideoStream* streams[] = {&streams_->depth, &streams_->color};
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(kTimeoutMs);
    // Short waits so that interrupt() is seen within a tenth of a second.
    while (!(depth.isValid() && color.isValid())) {
        if (interrupted_) return std::nullopt;
        if (std::chrono::steady_clock::now() > deadline) {
            lastError_ = name_ + ": no frames for 2 s (unplugged or stalled)";
            return std::nullopt;
        }
        int ready = -1;
        if (openni::OpenNI::waitForAnyStream(streams, 2, &ready, 100) != openni::STATUS_OK) {
            continue;
        }
        (ready == 0 ? streams_->depth : streams_->color).readFrame(ready == 0 ? &depth : &color);
    }
    Frame frame;
    const cv::Mat rgb(color.getHeight(), color.getWidth(), CV_8UC3,
                      const_cast<void*>(color.getData()), std::size_t(color.getStrideInBytes()));
    cv::cvtColor(rgb, frame.color, cv::COLOR_RGB2BGR);
    const cv::Mat mm(depth.getHeight(), depth.getWidth(), CV_16UC1,
                     const_cast<void*>(depth.getData()), std::size_t(depth.getStrideInBytes()));
    frame.depth = depthFromUnits(mm, 1000.0);
    if (frame.depth.size() != frame.color.size()) {
        cv::resize(frame.depth, frame.depth, frame.color.size(), 0, 0, cv::INTER_NEAREST);
    }
    const double hfov = streams_->color.getHorizontalFieldOfView();
    const double vfov = streams_->color.getVerticalFieldOfView();
    frame.intrinsics.width = frame.color.cols, frame.intrinsics.height = frame.color.rows;
    frame.intrinsics.fx = frame.color.cols / 2.0 / std::tan(hfov / 2.0);
    frame.intrinsics.fy = frame.color.rows / 2.0 / std::tan(vfov / 2.0);
    frame.intrinsics.cx = (frame.color.cols - 1) / 2.0;
    frame.intrinsics.cy = (frame.color.rows - 1) / 2.0;
    frame.timestampS = double(color.getTimestamp()) * 1e-6;
    frame.sequence = sequence_++;
    return frame;
}

}  // namespace lasergrasp::core
