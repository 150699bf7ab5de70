#include "io/CheckedPcd.h"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <pcl/io/pcd_io.h>

namespace lasergrasp::core {

namespace {

/// Why a PCD header cannot describe the file's cloud, or "". PCL 1.13 trusts any header its
/// readHeader() accepts, and that includes garbage bytes (no fields, no points): reading the body
/// of such a file crashes, so every size the body reader relies on is checked against the file.
std::string pcdHeaderProblem(const pcl::PCLPointCloud2& header, int dataType, unsigned int dataIdx,
                             std::size_t fileSize, const PcdRequirements& need) {
    if (header.fields.empty() || header.point_step == 0 || dataIdx > fileSize) {
        return "not a readable PCD file (no valid header)";
    }
    const auto find = [&](const std::string& name) -> const pcl::PCLPointField* {
        for (const auto& field : header.fields) {
            if (field.name == name) return &field;
        }
        return nullptr;
    };
    for (const char* axis : {"x", "y", "z"}) {
        const pcl::PCLPointField* field = find(axis);
        if (!field || field->datatype != pcl::PCLPointField::FLOAT32 || field->count != 1) {
            return std::string("has no float field ") + axis;
        }
    }
    if (need.rgb && !find("rgb") && !find("rgba")) return "has no rgb field";
    const std::uint64_t points = std::uint64_t{header.width} * header.height;
    if (points == 0) return "the cloud has no points";
    // PCL sums the field sizes in 32 bits: a huge COUNT wraps point_step round to a small value,
    // and the body reader then loops over billions of values per point.
    std::uint64_t pointBytes = 0;
    std::uint64_t valuesPerPoint = 0;  // the smallest ASCII body has "0 " per value
    for (const auto& field : header.fields) {
        pointBytes += static_cast<std::uint64_t>(pcl::getFieldSize(field.datatype)) * field.count;
        valuesPerPoint += std::max<std::uint32_t>(1, field.count);
    }
    if (pointBytes != header.point_step) return "not a readable PCD file (inconsistent fields)";
    // Divided rather than multiplied: a header may announce up to 2^64 points.
    const std::uint64_t bodyBytes = fileSize - dataIdx;
    const bool tooShort = dataType == 1 ? points > bodyBytes / header.point_step
                                        : points > (bodyBytes + 1) / (2 * valuesPerPoint);
    if ((dataType == 0 || dataType == 1) && tooShort) {
        return "not a readable PCD file (shorter than the " + std::to_string(points) +
               " points its header announces)";
    }
    // The compressed body states its own sizes, which cannot be checked before decompressing.
    if (dataType == 2 && !need.allowCompressed)
        return "binary_compressed PCD data is not supported (write binary)";
    if (dataType == 2 && bodyBytes < 8) return "not a readable PCD file (no compressed body)";
    if (dataType < 0 || dataType > 2) return "not a readable PCD file (unknown DATA type)";
    return "";
}

}  // namespace

pcl::PCLPointCloud2 readPcdChecked(const std::string& file, const PcdRequirements& need) {
    const auto fail = [&](const std::string& problem) { throw PcdError(file + ": " + problem); };
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) fail("file not found");
    // Read once into memory, so the header checks and the body read see the same bytes.
    std::ifstream in(file, std::ios::binary);
    std::ostringstream content;
    if (in) content << in.rdbuf();
    if (!in || in.bad()) fail("cannot read the file");
    const std::string bytes = content.str();

    pcl::PCDReader reader;
    pcl::PCLPointCloud2 blob;
    Eigen::Vector4f origin;
    Eigen::Quaternionf orientation;
    int version = 0;
    int dataType = 0;
    unsigned int dataIdx = 0;
    std::istringstream stream(bytes);
    int status = -1;
    try {
        status = reader.readHeader(stream, blob, origin, orientation, version, dataType, dataIdx);
        if (status == 0) {
            if (const std::string problem =
                    pcdHeaderProblem(blob, dataType, dataIdx, bytes.size(), need);
                !problem.empty()) {
                fail(problem);
            }
            if (dataType == 0) {
                stream.clear();
                stream.seekg(dataIdx);
                status = reader.readBodyASCII(stream, blob, version);
            } else {
                status = reader.readBodyBinary(reinterpret_cast<const unsigned char*>(bytes.data()),
                                               blob, version, dataType == 2, dataIdx);
            }
        }
    } catch (const PcdError&) {
        throw;
    } catch (const std::exception&) {
        status = -1;  // PCL throws on some malformed headers instead of returning an error
    }
    if (status != 0) fail("not a readable PCD file");
    return blob;
}

}  // namespace lasergrasp::core
