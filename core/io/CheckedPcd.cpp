#include "io/CheckedPcd.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

#include <pcl/io/pcd_io.h>

namespace lasergrasp::core {

namespace {

/// A PCD header is a few hundred bytes; one that runs on past this is refused.
constexpr std::size_t kMaxHeaderBytes = 64 * 1024;
/// The smallest point of a body PCL reads without decompressing: "0 0 0\n" in ASCII (binary
/// takes 12 bytes for x, y and z).
constexpr std::uint64_t kMinBytesPerPoint = 6;
/// How many times its file an uncompressed cloud can take in memory: a value takes at most 8
/// bytes there, and in the file its own bytes (binary) or at least 2 characters ("0 ", ASCII).
constexpr std::uint64_t kMaxCloudBytesPerFileByte = 4;

/// a * b, or UINT64_MAX when that overflows.
std::uint64_t saturatedProduct(std::uint64_t a, std::uint64_t b) {
    return b != 0 && a > UINT64_MAX / b ? UINT64_MAX : a * b;
}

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
    // PCL sizes the data at the POINTS line but reads header lines on past DATA, into the body: a
    // COUNT line there changes the point size after the data was sized, and the body readers
    // then run past the data's end.
    if (header.data.size() != saturatedProduct(points, header.point_step) ||
        header.row_step != std::uint64_t{header.point_step} * header.width) {
        return "not a readable PCD file (its data does not fit its fields)";
    }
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
    std::uint64_t points = 0;      ///< the larger of POINTS and WIDTH x HEIGHT (saturated)
    std::uint64_t cloudBytes = 0;  ///< points x the sum of SIZE x COUNT (saturated)
    bool compressed = false;       ///< the last DATA line says binary_compressed
    bool complete = true;          ///< the header ends within kMaxHeaderBytes
};

/// The numbers after a header line's key; reading stops at the first word that is not one.
std::vector<std::uint64_t> headerNumbers(std::istringstream& words) {
    std::vector<std::uint64_t> numbers;
    for (std::uint64_t number = 0; words >> number;) numbers.push_back(number);
    return numbers;
}

/// The bytes of one point: the sum over the fields of SIZE x COUNT. A field the SIZE line leaves
/// out counts as 8 bytes (the largest PCL knows), one the COUNT line leaves out as 1 value.
std::uint64_t pointBytes(const std::vector<std::uint64_t>& sizes,
                         const std::vector<std::uint64_t>& counts) {
    std::uint64_t bytes = 0;
    for (std::size_t i = 0; i < std::max(sizes.size(), counts.size()); ++i) {
        const std::uint64_t field =
            saturatedProduct(i < sizes.size() ? sizes[i] : 8, i < counts.size() ? counts[i] : 1);
        bytes = field > UINT64_MAX - bytes ? UINT64_MAX : bytes + field;
    }
    return bytes;
}

/// Whether a header line's first word names `key`: PCL compares only its first letters.
bool names(const std::string& word, const char* key) {
    return word.rfind(key, 0) == 0;
}

/// Whether a line starting with `word` is one PCL's header reader reads on after: one of its
/// keys, comments aside. It reads such lines on past DATA, into the body.
bool isHeaderKey(const std::string& word) {
    static const char* const keys[] = {"VERSION", "FIELDS", "COLUMNS",   "SIZE",   "TYPE", "COUNT",
                                       "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
    return std::any_of(std::begin(keys), std::end(keys),
                       [&](const char* key) { return names(word, key); });
}

AnnouncedSize announcedSize(const std::string& bytes) {
    std::istringstream header(bytes.substr(0, kMaxHeaderBytes));
    AnnouncedSize out;
    std::uint64_t points = 0, width = 0, height = 1, largestPointBytes = 0;
    std::vector<std::uint64_t> sizes, counts;
    bool ended = false;
    for (std::string line; !ended && std::getline(header, line);) {
        std::istringstream words(line);
        std::string key;
        if (!(words >> key) || key[0] == '#') continue;
        ended = !isHeaderKey(key);
        if (names(key, "DATA")) {
            std::string value;
            out.compressed = words >> value && names(value, "binary_compressed");
            continue;
        }
        // A key may repeat, and PCL acts on every line (each POINTS line allocates): the largest
        // value counts.
        const std::vector<std::uint64_t> numbers = headerNumbers(words);
        if (names(key, "SIZE")) sizes = numbers;
        if (names(key, "COUNT")) counts = numbers;
        largestPointBytes = std::max(largestPointBytes, pointBytes(sizes, counts));
        if (numbers.empty()) continue;  // malformed: PCL's to reject
        if (names(key, "POINTS")) points = std::max(points, numbers[0]);
        if (names(key, "WIDTH")) width = std::max(width, numbers[0]);
        if (names(key, "HEIGHT")) height = std::max(height, numbers[0]);
    }
    out.points = std::max(points, saturatedProduct(width, height));
    out.cloudBytes = saturatedProduct(out.points, largestPointBytes);
    out.complete = ended || bytes.size() <= kMaxHeaderBytes;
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
             std::to_string(need.maxFileBytes >> 20) + " MiB: io.limits.pcd_file_mib)");
    }
    // Read once into memory, so the header checks and the body read see the same bytes.
    std::ifstream in(file, std::ios::binary);
    std::ostringstream content;
    if (in) content << in.rdbuf();
    if (!in || in.bad()) fail("cannot read the file");
    const std::string bytes = content.str();
    const AnnouncedSize announced = announcedSize(bytes);
    if (!announced.complete) {
        fail("not a readable PCD file (its header runs on past " +
             std::to_string(kMaxHeaderBytes >> 10) + " KiB)");
    }
    if (announced.points > need.maxPoints) {
        fail("its header announces " + std::to_string(announced.points) +
             " points, more than the " + std::to_string(need.maxPoints) +
             " allowed (io.limits.cloud_points)");
    }
    if (announced.cloudBytes > need.maxCloudBytes) {
        fail("its header announces a cloud of " + std::to_string(announced.cloudBytes >> 20) +
             " MiB, more than the " + std::to_string(need.maxCloudBytes >> 20) +
             " MiB allowed (io.limits.cloud_mib)");
    }
    // A compressed body may hold more points than bytes: it is bounded by the limits alone.
    if (!announced.compressed &&
        (announced.points > bytes.size() / kMinBytesPerPoint ||
         announced.cloudBytes / kMaxCloudBytesPerFileByte > bytes.size())) {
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
