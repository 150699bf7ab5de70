#include "pose/TemplateLibrary.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>

#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>
#include <pcl/common/point_tests.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <nlohmann/json.hpp>

#include "common/AtomicFile.h"
#include "common/JsonInput.h"
#include "common/JsonMessage.h"
#include "common/WholeFile.h"
#include "io/CheckedPcd.h"

namespace lasergrasp::core {

namespace {

namespace fs = std::filesystem;
// Ordered so that metadata.json reads top-down as documented (schema first), not alphabetically.
using Json = nlohmann::ordered_json;

constexpr const char* kMetadataFile = "metadata.json";
constexpr double kYawTolerance = 1e-6;
constexpr double kRigidTolerance = 1e-6;

std::string number(double value) {
    std::ostringstream out;
    out << std::setprecision(9) << value;
    return out.str();
}

/// Why view i's turn is not one a capture can give (a phrase following the field name), or "":
/// view 0 is the initial template (no turn); the others are turned by increasing amounts below
/// a full turn. A guided capture records the turns it measured, so they need not be equal.
std::string yawProblem(const TemplateLibrary& library, int i) {
    const double yaw = library.views[std::size_t(i)].yawRad;
    if (i == 0)
        return std::abs(yaw) <= kYawTolerance
                   ? ""
                   : "is " + number(yaw) + " but view 0 is the initial template (0)";
    const double previous = library.views[std::size_t(i - 1)].yawRad;
    if (!(yaw > previous + kYawTolerance) || !(yaw < 2.0 * EIGEN_PI)) {
        return "is " + number(yaw) + "; turns must increase from view to view, from " +
               number(previous) + " (view " + std::to_string(i - 1) + ") to below 2*pi";
    }
    return "";
}

/// Why `transform` is not a rigid motion (a phrase following the field name), or "".
std::string rigidProblem(const Eigen::Isometry3d& transform) {
    const Eigen::Matrix4d& m = transform.matrix();
    if (!m.allFinite()) return "is not finite";
    const Eigen::RowVector4d lastRow(0.0, 0.0, 0.0, 1.0);
    if ((m.row(3) - lastRow).cwiseAbs().maxCoeff() > kRigidTolerance) {
        return "has a last row other than 0 0 0 1";
    }
    const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
    const double error = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (error > kRigidTolerance) {
        return "has a rotation that is not orthonormal (max |R^T R - I| = " + number(error) + ")";
    }
    if (r.determinant() < 0.0) return "has a reflection, not a rotation (determinant -1)";
    return "";
}

/// The first inconsistency of `library`, named by its metadata.json field, or "". Shared by save
/// and load so that a library that saves also loads. Clouds are left to the caller: a save has
/// them in memory, a load reads them only once the metadata is known to be sound.
std::string libraryProblem(const TemplateLibrary& library) {
    const int k = library.k;
    if (k < 1) return "k is " + std::to_string(k) + "; a library needs at least one view";
    if (library.views.size() != static_cast<std::size_t>(k)) {
        return "k is " + std::to_string(k) + " but there are " +
               std::to_string(library.views.size()) + " views";
    }
    const double leaf = library.capture.voxelLeafM;
    if (!std::isfinite(leaf) || leaf < 0.0) {
        return "capture.voxel_leaf_m is " + number(leaf) + "; it must be a length >= 0";
    }
    if (const std::string p = rigidProblem(library.cameraFromTurntable); !p.empty()) {
        return "camera_from_turntable " + p;
    }
    if (library.turntableFromGrasp) {
        if (const std::string p = rigidProblem(*library.turntableFromGrasp); !p.empty()) {
            return "turntable_from_grasp " + p;
        }
    }
    for (int i = 0; i < k; ++i) {
        const TemplateView& view = library.views[i];
        const std::string field = "views[" + std::to_string(i) + "]";
        if (view.index != i) {
            return field + ".index is " + std::to_string(view.index) +
                   "; views must be numbered 0 .. k-1 in order";
        }
        if (const std::string p = yawProblem(library, i); !p.empty())
            return field + ".yaw_rad " + p;
        for (std::size_t j = 0; j < view.vfh.size(); ++j) {
            if (!std::isfinite(view.vfh[j])) {
                return field + ".vfh[" + std::to_string(j) + "] is not a finite float";
            }
        }
    }
    return "";
}

Json transformToJson(const Eigen::Isometry3d& transform) {
    Json values = Json::array();
    for (int row = 0; row < 4; ++row) {
        for (int col = 0; col < 4; ++col) values.push_back(transform.matrix()(row, col));
    }
    return values;
}

/// 64-bit FNV-1a of a file's bytes: a stable name for a cloud's content.
std::string fileDigest(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::uint64_t hash = 14695981039346656037ull;
    for (std::istreambuf_iterator<char> it(in), end; it != end; ++it) {
        hash = (hash ^ static_cast<unsigned char>(*it)) * 1099511628211ull;
    }
    if (in.bad()) throw std::runtime_error(path.string() + ": cannot read the file back");
    std::ostringstream out;
    out << std::hex << std::setw(16) << std::setfill('0') << hash;
    return out.str();
}

/// Writes one view's cloud and returns its file name in `folder`. The name carries a digest of
/// the content, so a new cloud never replaces a file the current metadata.json names: a crash
/// before the new metadata is in place leaves the old library whole, not old descriptors over
/// new clouds. Saving an unchanged cloud rewrites the same name with the same bytes.
std::string writeCloud(const CloudXYZRGB& cloud, const fs::path& folder, int index) {
    const std::string stem = "view_" + std::to_string(index);
    const std::string tmp = temporaryPathFor((folder / (stem + ".pcd")).string());
    int status = -1;
    try {
        status = pcl::io::savePCDFileBinary(tmp, cloud);
    } catch (const std::exception&) {
        status = -1;  // PCL throws or returns an error depending on where the write failed
    }
    if (status != 0) {
        std::error_code ignored;
        fs::remove(tmp, ignored);
        throw std::runtime_error(tmp + ": cannot write the file");
    }
    const std::string name = stem + "_" + fileDigest(tmp) + ".pcd";
    replaceFileAtomically(tmp, (folder / name).string());
    return name;
}

/// Removes view files (and temporary files of an interrupted save) that metadata.json no longer
/// names. Best effort: the new library is already complete, a leftover only takes space.
void removeStaleViewFiles(const fs::path& folder, const std::set<std::string>& referenced) {
    std::error_code ec;
    std::vector<fs::path> stale;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        const auto endsWith = [&](const std::string& suffix) {
            return name.size() >= suffix.size() &&
                   name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
        };
        const bool viewFile =
            name.rfind("view_", 0) == 0 && (endsWith(".pcd") || endsWith(".pcd.tmp"));
        if (viewFile && it->is_regular_file(ec) && referenced.count(name) == 0) {
            stale.push_back(it->path());
        }
    }
    for (const fs::path& path : stale) fs::remove(path, ec);
}

/// Reads typed fields of metadata.json; every failure names the file and the field.
class MetadataReader {
public:
    explicit MetadataReader(std::string file) : file_(std::move(file)) {}

    [[noreturn]] void fail(const std::string& problem) const {
        throw TemplateLibraryError(file_ + ": " + problem);
    }

    const Json& member(const Json& object, const std::string& prefix, const char* key) const {
        const auto it = object.find(key);
        if (it == object.end()) fail(prefix + key + " is missing");
        return *it;
    }

    std::string text(const Json& object, const std::string& prefix, const char* key) const {
        const Json& value = member(object, prefix, key);
        if (!value.is_string()) mistyped(prefix + key, "a string", value);
        return value.get<std::string>();
    }

    double numberAt(const Json& value, const std::string& field) const {
        if (!value.is_number()) mistyped(field, "a number", value);
        return value.get<double>();
    }

    double number(const Json& object, const std::string& prefix, const char* key) const {
        return numberAt(member(object, prefix, key), prefix + key);
    }

    int integer(const Json& object, const std::string& prefix, const char* key) const {
        const Json& value = member(object, prefix, key);
        if (!value.is_number_integer()) mistyped(prefix + key, "an integer", value);
        const bool fits =
            value.is_number_unsigned()
                ? value.get<std::uint64_t>() <= static_cast<std::uint64_t>(INT_MAX)
                : value.get<std::int64_t>() >= INT_MIN && value.get<std::int64_t>() <= INT_MAX;
        if (!fits) fail(prefix + key + " is " + value.dump() + ", out of range");
        return value.get<int>();
    }

    const Json& object(const Json& parent, const std::string& prefix, const char* key) const {
        const Json& value = member(parent, prefix, key);
        if (!value.is_object()) mistyped(prefix + key, "an object", value);
        return value;
    }

    const Json& array(const Json& parent, const std::string& prefix, const char* key) const {
        const Json& value = member(parent, prefix, key);
        if (!value.is_array()) mistyped(prefix + key, "an array", value);
        return value;
    }

    /// A 4x4 matrix stored row by row as 16 numbers.
    Eigen::Isometry3d transform(const Json& parent, const char* key) const {
        const Json& values = array(parent, "", key);
        if (values.size() != 16) {
            fail(std::string(key) + " has " + std::to_string(values.size()) +
                 " numbers; a 4x4 matrix, row by row, has 16");
        }
        Eigen::Isometry3d transform;
        for (int i = 0; i < 16; ++i) {
            transform.matrix()(i / 4, i % 4) =
                numberAt(values[i], std::string(key) + "[" + std::to_string(i) + "]");
        }
        return transform;
    }

private:
    [[noreturn]] void mistyped(const std::string& field, const char* expected,
                               const Json& value) const {
        fail(field + " must be " + expected + ", not " + jsonValueForMessage(value).substr(0, 40));
    }

    std::string file_;
};

Json readJson(const fs::path& path, const MetadataReader& reader) {
    std::error_code ec;
    if (!fs::exists(path, ec) && !ec) reader.fail("missing (the folder holds no template library)");
    std::string text;
    try {
        text = readWholeFile(path);
    } catch (const WholeFileError& e) {
        reader.fail(e.what());
    }
    Json root;
    try {
        root = parseJsonWithin<Json>(text);
    } catch (const JsonInputError& e) {
        reader.fail(std::string("not valid JSON (") + e.what() + ")");
    }
    if (!root.is_object())
        reader.fail("expected a JSON object, not " + std::string(root.type_name()));
    return root;
}

CloudXYZRGBConstPtr readCloud(const fs::path& path, const std::string& namedBy) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
        throw TemplateLibraryError(path.string() + ": missing (named by " + namedBy + ")");
    try {
        auto cloud = std::make_shared<CloudXYZRGB>();
        pcl::fromPCLPointCloud2(readPcdChecked(path.string(), {true, false}), *cloud);
        // A view is a segmented cluster, dense: a NaN or an infinity in it would abort FLANN's
        // k-d tree at the first lock.
        for (std::size_t i = 0; i < cloud->size(); ++i) {
            if (!pcl::isFinite((*cloud)[i]))
                throw TemplateLibraryError(path.string() + ": point " + std::to_string(i) +
                                           " is not finite (named by " + namedBy + ")");
        }
        return cloud;
    } catch (const PcdError& e) {
        throw TemplateLibraryError(e.what());
    }
}

}  // namespace

Eigen::Isometry3d TemplateLibrary::viewFromInitial(int index) const {
    if (index < 0 || static_cast<std::size_t>(index) >= views.size()) {
        throw std::out_of_range("view " + std::to_string(index) + " is out of range (library \"" +
                                name + "\" has " + std::to_string(views.size()) + " views)");
    }
    return cameraFromTurntable * Eigen::AngleAxisd(views[index].yawRad, Eigen::Vector3d::UnitZ()) *
           cameraFromTurntable.inverse();
}

void saveTemplateLibrary(const TemplateLibrary& library, const std::string& dir) {
    const auto fail = [&](const std::string& problem) {
        throw TemplateLibraryError(dir + ": cannot save the library: " + problem);
    };
    std::string problem = libraryProblem(library);
    for (std::size_t i = 0; problem.empty() && i < library.views.size(); ++i) {
        if (!library.views[i].cloud || library.views[i].cloud->empty()) {
            problem = "views[" + std::to_string(i) + "].cloud is empty";
        }
    }
    if (!problem.empty()) fail(problem);

    const fs::path folder(dir);
    std::error_code ec;
    if (fs::exists(folder, ec) && !fs::is_directory(folder, ec)) fail("it is a file, not a folder");
    fs::create_directories(folder, ec);
    if (ec) fail("cannot create the folder (" + ec.message() + ")");

    try {
        const FolderWriteLock lock(dir);  // the loser of two saves is told, and changes nothing
        Json views = Json::array();
        std::set<std::string> referenced;
        for (const TemplateView& view : library.views) {
            const std::string cloudFile = writeCloud(*view.cloud, folder, view.index);
            referenced.insert(cloudFile);
            views.push_back({{"index", view.index},
                             {"yaw_rad", view.yawRad},
                             {"cloud", cloudFile},
                             {"vfh", view.vfh}});
        }
        Json meta;
        meta["schema"] = TemplateLibrary::kSchemaVersion;
        meta["name"] = library.name;
        meta["class"] = kindName(library.kind);
        meta["k"] = library.k;
        meta["capture"] = {{"source", library.capture.source},
                           {"created_utc", library.capture.createdUtc},
                           {"voxel_leaf_m", library.capture.voxelLeafM}};
        meta["camera_from_turntable"] = transformToJson(library.cameraFromTurntable);
        meta["views"] = std::move(views);
        if (library.turntableFromGrasp) {
            meta["turntable_from_grasp"] = transformToJson(*library.turntableFromGrasp);
        }
        // Last: renaming metadata.json in is what switches readers to the new library.
        writeFileAtomically((folder / kMetadataFile).string(), meta.dump(2) + "\n");
        removeStaleViewFiles(folder, referenced);
    } catch (const std::runtime_error& e) {
        fail(e.what());
    }
}

TemplateLibrary loadTemplateLibrary(const std::string& dir) {
    const fs::path folder(dir);
    std::error_code ec;
    const fs::file_status status = fs::status(folder, ec);
    // A symlink loop or a folder without permission is not "no such folder": say why.
    if (ec && status.type() != fs::file_type::not_found)
        throw TemplateLibraryError(dir + ": cannot be read (" + ec.message() + ")");
    if (!fs::exists(status)) throw TemplateLibraryError(dir + ": no such folder");
    if (!fs::is_directory(status)) throw TemplateLibraryError(dir + ": not a folder");
    const std::string metaFile = (folder / kMetadataFile).string();
    const MetadataReader reader(metaFile);
    const Json root = readJson(metaFile, reader);

    // The schema first: another schema may lay out every other field differently.
    const int schema = reader.integer(root, "", "schema");
    if (schema != TemplateLibrary::kSchemaVersion) {
        reader.fail("schema " + std::to_string(schema) +
                    " is not supported (this build reads schema " +
                    std::to_string(TemplateLibrary::kSchemaVersion) + ")");
    }

    TemplateLibrary library;
    library.name = reader.text(root, "", "name");
    const std::string className = reader.text(root, "", "class");
    const std::optional<ObjectKind> kind = kindFromName(className);
    if (!kind) {
        std::string known;
        for (ObjectKind each : kAllObjectKinds)
            known += (known.empty() ? "" : ", ") + kindName(each);
        reader.fail("class \"" + className + "\" is unknown (known: " + known + ")");
    }
    library.kind = *kind;
    library.k = reader.integer(root, "", "k");
    const Json& capture = reader.object(root, "", "capture");
    library.capture.source = reader.text(capture, "capture.", "source");
    library.capture.createdUtc = reader.text(capture, "capture.", "created_utc");
    library.capture.voxelLeafM = reader.number(capture, "capture.", "voxel_leaf_m");
    library.cameraFromTurntable = reader.transform(root, "camera_from_turntable");
    if (root.contains("turntable_from_grasp")) {
        library.turntableFromGrasp = reader.transform(root, "turntable_from_grasp");
    }

    std::vector<std::string> cloudFiles;
    const Json& views = reader.array(root, "", "views");
    for (std::size_t i = 0; i < views.size(); ++i) {
        const std::string field = "views[" + std::to_string(i) + "]";
        const std::string prefix = field + ".";
        if (!views[i].is_object()) reader.fail(field + " must be an object");
        TemplateView view;
        view.index = reader.integer(views[i], prefix, "index");
        view.yawRad = reader.number(views[i], prefix, "yaw_rad");
        const std::string cloudFile = reader.text(views[i], prefix, "cloud");
        if (cloudFile.empty() || cloudFile == "." || cloudFile == ".." ||
            fs::path(cloudFile).filename().string() != cloudFile) {
            // A path would let a library read files outside its own folder.
            reader.fail(prefix + "cloud must be a file name in the library folder, not \"" +
                        cloudFile + "\"");
        }
        cloudFiles.push_back(cloudFile);
        const Json& vfh = reader.array(views[i], prefix, "vfh");
        if (vfh.size() != view.vfh.size()) {
            reader.fail(prefix + "vfh has " + std::to_string(vfh.size()) + " values; a VFH has " +
                        std::to_string(view.vfh.size()));
        }
        for (std::size_t j = 0; j < vfh.size(); ++j) {
            const std::string entry = prefix + "vfh[" + std::to_string(j) + "]";
            const double value = reader.numberAt(vfh[j], entry);
            // Checked before the cast: a double beyond the float range has no float value.
            if (!(std::abs(value) <= std::numeric_limits<float>::max())) {
                reader.fail(entry + " is not a finite float");
            }
            view.vfh[j] = static_cast<float>(value);
        }
        library.views.push_back(std::move(view));
    }
    if (const std::string problem = libraryProblem(library); !problem.empty()) reader.fail(problem);

    for (std::size_t i = 0; i < library.views.size(); ++i) {
        library.views[i].cloud = readCloud(folder / cloudFiles[i],
                                           "views[" + std::to_string(i) + "].cloud of " + metaFile);
    }
    return library;
}

}  // namespace lasergrasp::core
