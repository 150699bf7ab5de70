#include "io/CheckedPcd.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <pcl/io/pcd_io.h>

namespace lasergrasp::core {

namespace {

/// A PCD header is a few hundred bytes; only this much is searched for its sizes.
constexpr std::size_t kMaxHeaderBytes = 64 * 1024;
/// The smallest point of a body PCL reads without decompressing: "0 0 0\n" in ASCII (binary
/// takes 12 bytes for x, y and z).
constexpr std::uint64_t kMinBytesPerPoint = 6;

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

/// Why a binary_compressed body at `dataIdx` of `bytes` cannot hold the `cloudBytes` its header
/// announces, or "": PCL takes its two sizes (compressed, uncompressed; 32 bits each) on trust,
/// reading past the file's end or allocating gigabytes.
std::string compressedBodyProblem(const std::string& bytes, unsigned int dataIdx,
                                  std::uint64_t cloudBytes) {
    std::uint32_t sizes[2] = {0, 0};
    std::memcpy(sizes, bytes.data() + dataIdx, sizeof sizes);  // 8 bytes, checked by the caller
    if (std::uint64_t{sizes[0]} > bytes.size() - dataIdx - sizeof sizes)
        return "not a readable PCD file (its compressed body runs past the end of the file)";
    if (sizes[1] != cloudBytes)
        return "not a readable PCD file (its compressed body does not hold the cloud)";
    return "";
}

/// What the header of a PCD file announces, read by hand because PCL's readHeader() allocates
/// all the points at once.
struct AnnouncedSize {
    std::uint64_t points = 0;  ///< the larger of POINTS and WIDTH x HEIGHT (saturated)
    bool compressed = false;   ///< DATA binary_compressed
};

AnnouncedSize announcedSize(const std::string& bytes) {
    std::istringstream header(bytes.substr(0, kMaxHeaderBytes));
    AnnouncedSize out;
    std::uint64_t points = 0, width = 0, height = 1;
    for (std::string line; std::getline(header, line);) {
        std::istringstream words(line);
        std::string key, value;
        if (!(words >> key >> value)) continue;
        if (key == "DATA") {
            out.compressed = value == "binary_compressed";
            break;
        }
        std::uint64_t number = 0;
        if (!(std::istringstream(value) >> number)) continue;  // malformed: PCL's to reject
        if (key == "POINTS") points = number;
        if (key == "WIDTH") width = number;
        if (key == "HEIGHT") height = number;
    }
    const std::uint64_t grid =
        height != 0 && width > UINT64_MAX / height ? UINT64_MAX : width * height;
    out.points = std::max(points, grid);
    return out;
}

}  // namespace

pcl::PCLPointCloud2 readPcdChecked(const std::string& file, const PcdRequirements& need) {
    const auto fail = [&](const std::string& problem) { throw PcdError(file + ": " + problem); };
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) fail("file not found");
    const std::uintmax_t size = std::filesystem::file_size(file, ec);
    if (!ec && size > need.maxFileBytes) {
        fail("too large (" + std::to_string(size >> 20) + " MiB, the limit is " +
             std::to_string(need.maxFileBytes >> 20) + " MiB)");
    }
    // Read once into memory, so the header checks and the body read see the same bytes.
    std::ifstream in(file, std::ios::binary);
    std::ostringstream content;
    if (in) content << in.rdbuf();
    if (!in || in.bad()) fail("cannot read the file");
    const std::string bytes = content.str();
    const AnnouncedSize announced = announcedSize(bytes);
    if (announced.points > need.maxPoints) {
        fail("its header announces " + std::to_string(announced.points) +
             " points, more than the " + std::to_string(need.maxPoints) + " allowed");
    }
    // A compressed body may hold more points than bytes: it is bounded by maxPoints alone.
    if (!announced.compressed && announced.points > bytes.size() / kMinBytesPerPoint) {
        fail("not a readable PCD file (shorter than the " + std::to_string(announced.points) +
             " points its header announces)");
    }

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
            std::string problem = pcdHeaderProblem(blob, dataType, dataIdx, bytes.size(), need);
            if (problem.empty() && dataType == 2) {
                problem = compressedBodyProblem(
                    bytes, dataIdx, std::uint64_t{blob.width} * blob.height * blob.point_step);
            }
            if (!problem.empty()) fail(problem);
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
