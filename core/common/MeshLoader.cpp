#include "common/MeshLoader.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

namespace lasergrasp::core {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& problem) {
    throw SceneError(path + ": " + problem);
}

void checkReadable(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (!fs::exists(status)) fail(path, "file not found");
    if (fs::is_directory(status)) fail(path, "is a directory, not a mesh file");
    if (!std::ifstream(path, std::ios::binary)) fail(path, "file cannot be read (permissions?)");
    if (fs::file_size(path, ec) == 0) fail(path, "file is empty");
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
    const aiScene* scene = importer.ReadFile(
        path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_GenSmoothNormals |
                  aiProcess_SortByPType | aiProcess_PreTransformVertices |
                  aiProcess_ValidateDataStructure | aiProcess_FindInvalidData);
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
