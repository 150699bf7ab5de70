#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace lasergrasp::core {

/// A person's label of one frame of a recording: is the dot there, and where.
struct LaserLabel {
    bool visible = false;
    cv::Point2f pixel;
    std::optional<int> object;  ///< the object the user means (its id), when labelled
};

/// The fields of a CSV row split at commas (the project's label files never quote); a trailing
/// comma gives an empty last field.
std::vector<std::string> splitCsvRow(const std::string& line);

/// A pixel coordinate of a label file: a number, finite and within the range of a float (a
/// label is a float: 1e300 would become an infinity, and "nan" or "inf" would pass as numbers).
/// Throws std::runtime_error "WHERE: FIELD is 'TEXT', not a finite pixel coordinate".
float labelCoordinate(const std::string& text, const std::string& where, const char* field);

/// labels.csv: a header `frame,visible,x,y[,object]`, then one line per labelled frame (frame
/// = the source's frame index from 0; visible 0/1; x, y in pixels, ignored when not visible).
/// Throws std::runtime_error naming the file and line of the first bad line.
std::map<std::uint64_t, LaserLabel> readLaserLabels(const std::filesystem::path& file);
/// Writes labels in the same format (the labelling aid saves with it).
void writeLaserLabels(const std::filesystem::path& file,
                      const std::map<std::uint64_t, LaserLabel>& labels);

}  // namespace lasergrasp::core
