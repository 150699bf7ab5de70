#include "common/MeshLoader.h"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include "common/InputLimits.h"

namespace lasergrasp::core {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& problem) {
    throw SceneError(path + ": " + problem);
}

/// Bytes one value of a PLY property type takes at least: its size in a binary file, a digit and
/// a separator in an ASCII one.
std::uintmax_t plyValueBytes(const std::string& type, bool ascii) {
    if (ascii) return 2;
    if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
    if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
    if (type == "double" || type == "float64") return 8;
    return 4;
}

/// Why a PLY file cannot hold the elements its header announces, or empty (also for a file that
/// is not PLY). assimp allocates what the header announces before it reads the body, so a header
/// saying 10^9 vertices took 8-12 GB and a minute before failing; no library checks this first.
std::string plyAnnouncementProblem(const std::string& path, std::uintmax_t fileBytes) {
    std::ifstream in(path, std::ios::binary);
    std::string line;
    if (!std::getline(in, line) || line.rfind("ply", 0) != 0) return {};
    bool ascii = false;
    std::uintmax_t needed = 0, count = 0;
    for (int lines = 0; std::getline(in, line) && lines < 10000; ++lines) {
        std::istringstream words(line);
        std::string word, type;
        words >> word;
        if (word == "format") {
            words >> type;
            ascii = type == "ascii";
        } else if (word == "element") {
            words >> type >> count;
            if (!words) return "its header has an element line that is not 'element NAME COUNT'";
        } else if (word == "property") {
            words >> type;
            if (type == "list") words >> type;  // the count's type: at least that per element
            const std::uintmax_t bytes = plyValueBytes(type, ascii);
            // By division, so that no announced count overflows the sum (needed <= fileBytes).
            if (count > (fileBytes - needed) / bytes) {
                return "its header announces more elements than the file's " +
                       std::to_string(fileBytes) + " bytes can hold (is it cut short?)";
            }
            needed += count * bytes;
        } else if (word == "end_header") {
            return {};
        }
    }
    return "its header has no end_header line";
}

void checkReadable(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (!fs::exists(status)) fail(path, "file not found");
    if (fs::is_directory(status)) fail(path, "is a directory, not a mesh file");
    if (!std::ifstream(path, std::ios::binary)) fail(path, "file cannot be read (permissions?)");
    const std::uintmax_t bytes = fs::file_size(path, ec);
    if (bytes == 0) fail(path, "file is empty");
    if (const std::uintmax_t most = inputLimits().meshFileBytes(); bytes > most) {
        fail(path, "file is larger than the " + std::to_string(most >> 20) +
                       " MiB a mesh may have (io.limits.mesh_file_mib)");
    }
    if (const std::string why = plyAnnouncementProblem(path, bytes); !why.empty()) fail(path, why);
}

/// Why the imported scene cannot be post-processed, or empty: assimp's PLY reader leaves a face
/// with no index in a file cut short, flagged as a polygon, and its triangulation then fails an
/// assertion (Debian builds assimp with them on) that aborts the process. Its own validation lets
/// such a face through, so the faces are looked at here before any post-processing step.
std::string faceProblem(const aiScene& scene) {
    for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
        const aiMesh& mesh = *scene.mMeshes[m];
        for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
            if (mesh.mFaces[f].mNumIndices == 0) {
                return "face " + std::to_string(f + 1) + " of mesh " + std::to_string(m + 1) +
                       " has no vertex (is the file cut short?)";
            }
        }
    }
    return {};
}

}  // namespace

Mesh loadMeshFile(const std::string& path, double scale) {
    if (!std::isfinite(scale) || scale <= 0.0) {
        std::ostringstream text;
        text << "scale " << scale << " must be a positive number";
        fail(path, text.str());
    }
    checkReadable(path);

    Assimp::Importer importer;
    // Points and lines are dropped so that only triangles remain; PreTransformVertices applies
    // every node's transform and merges the node hierarchy into plain meshes.
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                                aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    const aiScene* scene = importer.ReadFile(path, aiProcess_ValidateDataStructure);
    if (scene != nullptr) {
        if (const std::string why = faceProblem(*scene); !why.empty()) fail(path, why);
        scene = importer.ApplyPostProcessing(
            aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_GenSmoothNormals |
            aiProcess_SortByPType | aiProcess_PreTransformVertices | aiProcess_FindInvalidData);
    }
    if (scene == nullptr) {
        const std::string error = importer.GetErrorString();
        // assimp reports a parsable file without faces as a failed validation; say it plainly.
        const bool empty = error.find("mNumMeshes is 0") != std::string::npos ||
                           error.find("No meshes remaining") != std::string::npos;
        fail(path,
             (empty ? "contains no triangles (assimp: " : "cannot be read as a mesh (assimp: ") +
                 error + ")");
    }

    Mesh mesh;
    const float s = static_cast<float>(scale);
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh* in = scene->mMeshes[m];
        if ((in->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) continue;
        const int offset = static_cast<int>(mesh.vertices.size());
        for (unsigned v = 0; v < in->mNumVertices; ++v) {
            const aiVector3D& p = in->mVertices[v];
            mesh.vertices.emplace_back(s * p.x, s * p.y, s * p.z);
            if (!mesh.vertices.back().allFinite())
                fail(path, "has a vertex that is not a finite number");
            if (in->HasNormals()) {
                const aiVector3D& n = in->mNormals[v];
                mesh.normals.emplace_back(n.x, n.y, n.z);
            }
        }
        for (unsigned f = 0; f < in->mNumFaces; ++f) {
            const aiFace& face = in->mFaces[f];
            if (face.mNumIndices != 3) continue;
            mesh.triangles.emplace_back(offset + static_cast<int>(face.mIndices[0]),
                                        offset + static_cast<int>(face.mIndices[1]),
                                        offset + static_cast<int>(face.mIndices[2]));
        }
    }
    if (mesh.triangles.empty()) fail(path, "contains no triangles");

    // Normals from the file are kept (they may carry the author's smoothing); a file where any
    // are missing or degenerate gets them all recomputed so that they stay consistent.
    bool normalsUsable = mesh.normals.size() == mesh.vertices.size();
    for (size_t i = 0; normalsUsable && i < mesh.normals.size(); ++i) {
        const float len = mesh.normals[i].norm();
        normalsUsable = std::isfinite(len) && len > 1e-6f;
        if (normalsUsable) mesh.normals[i] /= len;
    }
    if (!normalsUsable) mesh.computeNormals();
    return mesh;
}

void rotateYUpToZUp(Mesh& mesh) {
    // A +90 degree rotation about x: file +y (up) becomes +z, file +z (towards the viewer)
    // becomes -y.
    const auto rotate = [](Eigen::Vector3f& v) { v = Eigen::Vector3f(v.x(), -v.z(), v.y()); };
    for (auto& v : mesh.vertices) rotate(v);
    for (auto& n : mesh.normals) rotate(n);
}

void restOnTable(Mesh& mesh) {
    if (mesh.vertices.empty()) return;
    const Eigen::Vector3f lo = mesh.minCorner();
    const Eigen::Vector3f hi = mesh.maxCorner();
    const Eigen::Vector3f shift(-(lo.x() + hi.x()) / 2.0f, -(lo.y() + hi.y()) / 2.0f, -lo.z());
    for (auto& v : mesh.vertices) v += shift;
}

}  // namespace lasergrasp::core
