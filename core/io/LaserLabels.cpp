#include "io/LaserLabels.h"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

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

std::map<std::uint64_t, LaserLabel> readLaserLabels(const fs::path& file) {
    std::ifstream in(file);
    if (!in) throw std::runtime_error(file.string() + ": cannot read the labels");
    std::string line;
    if (!std::getline(in, line) || line.rfind("frame,visible,x,y", 0) != 0) {
        throw std::runtime_error(file.string() + ": the first line must be frame,visible,x,y");
    }
    std::map<std::uint64_t, LaserLabel> labels;
    for (int number = 2; std::getline(in, line); ++number) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) continue;
        const auto fields = splitCsvRow(line);
        try {
            if (fields.size() < 4) throw std::invalid_argument("too few fields");
            LaserLabel label;
            label.visible = std::stoi(fields[1]) != 0;
            label.pixel = {label.visible ? std::stof(fields[2]) : 0.0f,
                           label.visible ? std::stof(fields[3]) : 0.0f};
            if (fields.size() > 4 && !fields[4].empty()) label.object = std::stoi(fields[4]);
            labels[std::stoull(fields[0])] = label;
        } catch (const std::exception&) {
            throw std::runtime_error(file.string() + ", line " + std::to_string(number) +
                                     ": expected frame,visible,x,y[,object], got '" + line + "'");
        }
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
