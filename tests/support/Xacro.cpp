#include "support/Xacro.h"

#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>

namespace lasergrasp::test {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

std::string xacroText(const std::string& path) {
    std::ifstream in(path);
    const std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return std::regex_replace(raw, std::regex(R"(<!--[\s\S]*?-->)"), "");
}

std::map<std::string, std::string> xacroProperties(const std::string& text) {
    std::map<std::string, std::string> property;
    const std::regex pattern(R"re(<xacro:property name="([^"]+)" value="([^"]*)")re");
    for (std::sregex_iterator it(text.begin(), text.end(), pattern), end; it != end; ++it) {
        property[(*it)[1]] = (*it)[2];
    }
    return property;
}

double xacroNumber(std::string token) {
    double sign = 1.0;
    const auto takeMinus = [&] {
        if (!token.empty() && token[0] == '-') {
            sign = -sign;
            token.erase(0, 1);
        }
    };
    takeMinus();
    if (token.rfind("${", 0) == 0) token = token.substr(2, token.size() - 3);
    takeMinus();
    if (token.rfind("J_PI", 0) != 0) return sign * std::stod(token);
    const std::size_t slash = token.find('/');
    return sign * kPi / (slash == std::string::npos ? 1.0 : std::stod(token.substr(slash + 1)));
}

Eigen::Isometry3d urdfOrigin(const std::string& xyz, const std::string& rpy) {
    std::istringstream xyzIn(xyz), rpyIn(rpy);
    std::string x, y, z, roll, pitch, yaw;
    xyzIn >> x >> y >> z;
    rpyIn >> roll >> pitch >> yaw;
    Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
    origin.translation() << xacroNumber(x), xacroNumber(y), xacroNumber(z);
    origin.linear() = (Eigen::AngleAxisd(xacroNumber(yaw), Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(xacroNumber(pitch), Eigen::Vector3d::UnitY()) *
                       Eigen::AngleAxisd(xacroNumber(roll), Eigen::Vector3d::UnitX()))
                          .matrix();
    return origin;
}

}  // namespace lasergrasp::test
