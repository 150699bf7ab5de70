#pragma once

#include <cstdint>

namespace lasergrasp::core {

/// The largest inputs the readers accept, each checked before anything is allocated for it.
/// The defaults here are the parameter table's (io.limits.*, params/Parameters.def uses them).
struct InputLimits {
    int textFileMib = 64;          ///< scenes, parameters, library metadata, configs, lists
    int jsonDepth = 64;            ///< nesting levels of any JSON file
    int meshFileMib = 1024;        ///< mesh files read by assimp
    int pcdFileMib = 1024;         ///< PCD files
    int cloudPoints = 50'000'000;  ///< points a PCD header may announce
    int cloudMib = 1024;           ///< bytes a PCD header's points and fields may take

    std::uint64_t textFileBytes() const { return mebibytes(textFileMib); }
    std::uint64_t meshFileBytes() const { return mebibytes(meshFileMib); }
    std::uint64_t pcdFileBytes() const { return mebibytes(pcdFileMib); }
    std::uint64_t cloudBytes() const { return mebibytes(cloudMib); }

private:
    static std::uint64_t mebibytes(int mib) { return std::uint64_t(mib) << 20; }
};

/// The limits in force in this process: the defaults until setInputLimits.
InputLimits inputLimits();

/// Puts `limits` in force for every reader of the process, from any thread. Process-wide rather
/// than passed along because the readers sit below every loading API (a scene reads its meshes,
/// a library its clouds, a recording its frames): the apps call it whenever their parameters
/// change (params/InputLimitParameters.h), and no caller can forget to forward them.
void setInputLimits(const InputLimits& limits);

}  // namespace lasergrasp::core
