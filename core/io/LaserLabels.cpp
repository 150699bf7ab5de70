#include "io/LaserLabels.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/WholeFile.h"

namespace lasergrasp::core {

namespace fs = std::filesystem;

std::vector<std::string> splitCsvRow(const std::string& line) {
    std::vector<std::string> fields;
    std::stringstream in(line);
    std::string field;
    while (std::getline(in, field, ',')) fields.push_back(field);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    return fields;
}

float labelCoordinate(const std::string& text, const std::string& where, const char* field) {
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() ||
        !(std::abs(value) <= std::numeric_limits<float>::max())) {
        throw std::runtime_error(where + ": " + field + " is '" + text +
                                 "', not a finite pixel coordinate");
    }
    return static_cast<float>(value);
}

std::map<std::uint64_t, LaserLabel> readLaserLabels(const fs::path& file) {
    std::istringstream in;
    try {
        in.str(readWholeFile(file));
    } catch (const WholeFileError& e) {
        throw std::runtime_error(file.string() + ": cannot read the labels: " + e.what());
    }
    std::string line;
    if (!std::getline(in, line) || line.rfind("frame,visible,x,y", 0) != 0) {
        throw std::runtime_error(file.string() + ": the first line must be frame,visible,x,y");
    }
    std::map<std::uint64_t, LaserLabel> labels;
    for (int number = 2; std::getline(in, line); ++number) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) continue;
        const auto fields = splitCsvRow(line);
        const std::string where = file.string() + ", line " + std::to_string(number);
        LaserLabel label;
        std::uint64_t frame = 0;
        try {
            if (fields.size() < 4) throw std::invalid_argument("too few fields");
            label.visible = std::stoi(fields[1]) != 0;
            if (fields.size() > 4 && !fields[4].empty()) label.object = std::stoi(fields[4]);
            frame = std::stoull(fields[0]);
        } catch (const std::exception&) {
            throw std::runtime_error(where + ": expected frame,visible,x,y[,object], got '" + line +
                                     "'");
        }
        if (label.visible) {
            label.pixel = {labelCoordinate(fields[2], where, "x"),
                           labelCoordinate(fields[3], where, "y")};
        }
        labels[frame] = label;
    }
    return labels;
}

void writeLaserLabels(const fs::path& file, const std::map<std::uint64_t, LaserLabel>& labels) {
    std::ofstream out(file);
    out << "frame,visible,x,y,object\n";
    for (const auto& [frame, label] : labels) {
        out << frame << ',' << (label.visible ? 1 : 0) << ',' << label.pixel.x << ','
            << label.pixel.y << ',' << (label.object ? std::to_string(*label.object) : "") << '\n';
    }
    if (!out) throw std::runtime_error(file.string() + ": cannot write the labels");
}

}  // namespace lasergrasp::core
