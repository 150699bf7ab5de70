#include "io/ros/RosbagSequence.h"

#include <limits>
#include <set>

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "io/DepthImage.h"
#include "io/SourceError.h"
#include "io/TimePairing.h"

namespace lasergrasp::core {

namespace {

constexpr double kMaxPairGapS = 0.02;
const std::set<std::string> kColourEncodings = {"rgb8", "bgr8", "rgba8", "bgra8", "mono8"};
const std::set<std::string> kDepthEncodings = {"16UC1", "32FC1"};

/// The message's pixels as a Mat of `type` over its own buffer; SourceError if the sizes lie.
cv::Mat pixels(const sensor_msgs::Image& image, int type, const std::string& where) {
    const std::size_t rowBytes = std::size_t(image.width) * CV_ELEM_SIZE(type);
    if (image.width == 0 || image.height == 0 || image.step < rowBytes ||
        image.data.size() < std::size_t(image.step) * image.height) {
        throw SourceError(where + ": an image whose size, step and data do not agree");
    }
    if (image.is_bigendian) throw SourceError(where + ": big-endian images are not supported");
    return cv::Mat(int(image.height), int(image.width), type,
                   const_cast<std::uint8_t*>(image.data.data()), image.step);
}

cv::Mat colourOf(const sensor_msgs::Image& image, const std::string& where) {
    cv::Mat bgr;
    const std::string& e = image.encoding;
    if (e == "bgr8")
        bgr = pixels(image, CV_8UC3, where).clone();
    else if (e == "rgb8")
        cv::cvtColor(pixels(image, CV_8UC3, where), bgr, cv::COLOR_RGB2BGR);
    else if (e == "bgra8")
        cv::cvtColor(pixels(image, CV_8UC4, where), bgr, cv::COLOR_BGRA2BGR);
    else if (e == "rgba8")
        cv::cvtColor(pixels(image, CV_8UC4, where), bgr, cv::COLOR_RGBA2BGR);
    else if (e == "mono8")
        cv::cvtColor(pixels(image, CV_8UC1, where), bgr, cv::COLOR_GRAY2BGR);
    else
        throw SourceError(where + ": colour encoding '" + e + "' is not one it reads");
    return bgr;
}

cv::Mat depthOf(const sensor_msgs::Image& image, const std::string& where) {
    cv::Mat metres;
    if (image.encoding == "16UC1") {
        metres = depthFromUnits(pixels(image, CV_16UC1, where), 1000.0);
    } else if (image.encoding == "32FC1") {
        metres = pixels(image, CV_32FC1, where).clone();
        metres.setTo(std::numeric_limits<float>::quiet_NaN(), metres <= 0);
    } else {
        throw SourceError(where + ": depth encoding '" + image.encoding +
                          "' is not 16UC1 (mm) or 32FC1 (m)");
    }
    return metres;
}

constexpr const char* kRawType = "sensor_msgs/Image";
constexpr const char* kCompressedType = "sensor_msgs/CompressedImage";
/// compressed_depth_image_transport puts a 12-byte header (format, two depth parameters)
/// before the PNG of a "compressedDepth" message.
constexpr std::size_t kCompressedDepthHeader = 12;

/// What an image topic carries, read off its first message.
enum class TopicKind { Other, Colour, Depth };

TopicKind kindOf(rosbag::Bag& bag, const rosbag::ConnectionInfo& c) {
    rosbag::View first(bag, rosbag::TopicQuery(c.topic));
    if (first.begin() == first.end()) return TopicKind::Other;
    if (c.datatype == kRawType) {
        const auto image = first.begin()->instantiate<sensor_msgs::Image>();
        if (image && kColourEncodings.count(image->encoding)) return TopicKind::Colour;
        if (image && kDepthEncodings.count(image->encoding)) return TopicKind::Depth;
    } else if (c.datatype == kCompressedType) {
        const auto image = first.begin()->instantiate<sensor_msgs::CompressedImage>();
        if (!image) return TopicKind::Other;
        return image->format.find("compressedDepth") != std::string::npos ? TopicKind::Depth
                                                                          : TopicKind::Colour;
    }
    return TopicKind::Other;
}

/// The colour image of a raw or compressed (JPEG, PNG) image message.
cv::Mat colourOfMessage(const rosbag::MessageInstance& m, const std::string& where) {
    if (const auto raw = m.instantiate<sensor_msgs::Image>()) return colourOf(*raw, where);
    const auto compressed = m.instantiate<sensor_msgs::CompressedImage>();
    if (!compressed) throw SourceError(where + ": not an image message");
    cv::Mat bgr = cv::imdecode(compressed->data, cv::IMREAD_COLOR);
    if (bgr.empty()) throw SourceError(where + ": compressed data OpenCV cannot decode");
    return bgr;
}

/// The metric depth of a raw or compressedDepth (16-bit PNG, millimetres) message.
cv::Mat depthOfMessage(const rosbag::MessageInstance& m, const std::string& where) {
    if (const auto raw = m.instantiate<sensor_msgs::Image>()) return depthOf(*raw, where);
    const auto compressed = m.instantiate<sensor_msgs::CompressedImage>();
    if (!compressed) throw SourceError(where + ": not an image message");
    if (compressed->format.rfind("16UC1", 0) != 0 ||
        compressed->data.size() <= kCompressedDepthHeader) {
        throw SourceError(where + ": compressed depth '" + compressed->format +
                          "' is not 16UC1 compressedDepth png");
    }
    const std::vector<std::uint8_t> png(compressed->data.begin() + kCompressedDepthHeader,
                                        compressed->data.end());
    const cv::Mat mm = cv::imdecode(png, cv::IMREAD_UNCHANGED);
    if (mm.type() != CV_16UC1) throw SourceError(where + ": compressed depth is not a 16-bit PNG");
    return depthFromUnits(mm, 1000.0);
}

/// When an image was taken: its header stamp, or the time the bag received it when the driver
/// left the stamp at zero. Receive times can differ by tens of milliseconds between the colour
/// and the depth of one frame, so the stamps are what pairs them.
double captureTimeS(const rosbag::MessageInstance& m) {
    ros::Time stamp;
    if (const auto raw = m.instantiate<sensor_msgs::Image>()) {
        stamp = raw->header.stamp;
    } else if (const auto compressed = m.instantiate<sensor_msgs::CompressedImage>()) {
        stamp = compressed->header.stamp;
    }
    return stamp.isZero() ? m.getTime().toSec() : stamp.toSec();
}

/// The messages sorted by captureTimeS, with those times.
std::vector<double> sortByCaptureTime(std::vector<rosbag::MessageInstance>& messages) {
    std::vector<std::pair<double, std::size_t>> order;
    for (std::size_t i = 0; i < messages.size(); ++i) {
        order.emplace_back(captureTimeS(messages[i]), i);
    }
    std::stable_sort(order.begin(), order.end());
    std::vector<rosbag::MessageInstance> sorted;
    std::vector<double> times;
    for (const auto& [time, i] : order) {
        sorted.push_back(messages[i]);
        times.push_back(time);
    }
    messages = std::move(sorted);
    return times;
}

}  // namespace

struct RosbagSequence::Bag {
    std::string file;
    rosbag::Bag bag;
    std::string rgbTopic, depthTopic, infoTopic;
    std::vector<rosbag::MessageInstance> rgb, depth;         ///< valid while `bag` is open
    std::vector<double> rgbTimes, depthTimes;                ///< captureTimeS, ascending
    std::vector<std::pair<std::size_t, std::size_t>> pairs;  ///< {rgb, depth} per frame
    std::optional<CameraIntrinsics> intrinsics;

    std::vector<rosbag::MessageInstance> messages(const std::string& topic) {
        std::vector<rosbag::MessageInstance> out;
        if (topic.empty()) return out;
        rosbag::View view(bag, rosbag::TopicQuery(topic));
        for (const rosbag::MessageInstance& m : view) out.push_back(m);
        return out;
    }
    void findTopics(const SourceUri& uri);
    void readIntrinsics(const SourceUri& uri);
};

void RosbagSequence::Bag::findTopics(const SourceUri& uri) {
    rgbTopic = uri.option("rgb");
    depthTopic = uri.option("depth");
    infoTopic = uri.option("info");
    rosbag::View all(bag);
    std::string listed;
    // Raw topics are taken before compressed ones of the same kind: connections are visited
    // raw first.
    auto connections = all.getConnections();
    std::stable_sort(connections.begin(), connections.end(), [](auto* a, auto* b) {
        return a->datatype == kRawType && b->datatype != kRawType;
    });
    for (const rosbag::ConnectionInfo* c : connections) {
        listed += " " + c->topic + " (" + c->datatype + ")";
        if (c->datatype == "sensor_msgs/CameraInfo" && infoTopic.empty()) infoTopic = c->topic;
        if (c->topic == rgbTopic || c->topic == depthTopic) continue;
        const TopicKind kind = kindOf(bag, *c);
        if (rgbTopic.empty() && kind == TopicKind::Colour) rgbTopic = c->topic;
        if (depthTopic.empty() && kind == TopicKind::Depth) depthTopic = c->topic;
    }
    if (rgbTopic.empty()) {
        throw SourceError(
            file + ": no image topic of colour (sensor_msgs/Image rgb8, bgr8, mono8, " +
            "or CompressedImage);" + " topics:" + (listed.empty() ? " none" : listed));
    }
    rgb = messages(rgbTopic);
    depth = messages(depthTopic);
    if (rgb.empty()) throw SourceError(file + ": no messages on " + rgbTopic);
    if (!depthTopic.empty() && depth.empty()) {
        throw SourceError(file + ": no messages on " + depthTopic);
    }
}

void RosbagSequence::Bag::readIntrinsics(const SourceUri& uri) {
    intrinsics = uri.intrinsics();
    if (intrinsics || infoTopic.empty()) return;
    const auto info = messages(infoTopic);
    const auto message =
        info.empty() ? nullptr : info.front().instantiate<sensor_msgs::CameraInfo>();
    if (!message) throw SourceError(file + ": no CameraInfo message on " + infoTopic);
    CameraIntrinsics c;
    c.fx = message->K[0], c.fy = message->K[4], c.cx = message->K[2], c.cy = message->K[5];
    if (!(c.fx > 0 && c.fy > 0))
        throw SourceError(file + ": the CameraInfo on " + infoTopic +
                          " has no focal length (K is zero)");
    intrinsics = c;
}

RosbagSequence::RosbagSequence(const SourceUri& uri) : bag_(std::make_unique<Bag>()) {
    bag_->file = uri.location;
    try {
        bag_->bag.open(uri.location, rosbag::bagmode::Read);
        bag_->findTopics(uri);
        bag_->readIntrinsics(uri);
    } catch (const rosbag::BagException& e) {
        throw SourceError(uri.location + ": not a readable ROS 1 bag (" + e.what() + ")");
    }
    if (!bag_->depth.empty() && !bag_->intrinsics) {
        throw SourceError(uri.location + ": depth without a CameraInfo topic; give ?info=TOPIC " +
                          "or ?fx=..&fy=..&cx=..&cy=..");
    }
    bag_->rgbTimes = sortByCaptureTime(bag_->rgb);
    bag_->depthTimes = sortByCaptureTime(bag_->depth);
    if (bag_->depth.empty()) {
        for (std::size_t i = 0; i < bag_->rgb.size(); ++i) bag_->pairs.emplace_back(i, 0);
    } else {
        bag_->pairs = pairNearestInTime(bag_->rgbTimes, bag_->depthTimes, kMaxPairGapS);
        if (bag_->pairs.empty()) {
            throw SourceError(uri.location + ": no colour image has a depth image within 20 ms");
        }
    }
}

RosbagSequence::~RosbagSequence() = default;

std::string RosbagSequence::name() const {
    return "rosbag: " + bag_->file + " (" + bag_->rgbTopic +
           (bag_->depthTopic.empty() ? ", no depth" : ", " + bag_->depthTopic) + ")";
}

std::size_t RosbagSequence::size() const {
    return bag_->pairs.size();
}

double RosbagSequence::timestampS(std::size_t index) const {
    const auto time = [&](std::size_t i) { return bag_->rgbTimes[bag_->pairs[i].first]; };
    return time(index) - time(0);
}

bool RosbagSequence::hasDepth() const {
    return !bag_->depth.empty();
}

std::optional<Frame> RosbagSequence::read(std::size_t index) {
    const auto [c, d] = bag_->pairs.at(index);
    const std::string where = bag_->file + ", " + bag_->rgbTopic + " #" + std::to_string(c);
    Frame frame;
    try {
        frame.color = colourOfMessage(bag_->rgb[c], where);
        if (hasDepth()) {
            const std::string at = bag_->file + ", " + bag_->depthTopic + " #" + std::to_string(d);
            frame.depth = depthOfMessage(bag_->depth[d], at);
            if (frame.depth.size() != frame.color.size()) {
                throw SourceError(at + ": depth of another size than its colour image");
            }
        }
    } catch (const rosbag::BagException& e) {
        throw SourceError(where + ": " + e.what());
    } catch (const ros::Exception& e) {
        throw SourceError(where + ": a broken message (" + e.what() + ")");
    }
    frame.intrinsics =
        bag_->intrinsics.value_or(CameraIntrinsics::nominal(frame.color.cols, frame.color.rows));
    frame.intrinsics.width = frame.color.cols, frame.intrinsics.height = frame.color.rows;
    return frame;
}

}  // namespace lasergrasp::core
