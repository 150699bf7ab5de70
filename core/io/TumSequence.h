#pragma once

#include <filesystem>
#include <vector>

#include "io/FrameSequence.h"
#include "io/SourceUri.h"

namespace lasergrasp::core {

/// One line of a TUM list file (rgb.txt, depth.txt): when, and which image.
struct TumEntry {
    double timestampS = 0.0;
    std::string file;  ///< relative to the sequence folder
};

/// A colour image and the depth image nearest to it in time.
struct TumPair {
    TumEntry rgb;
    TumEntry depth;
};

/// `tum:DIR`: a TUM RGB-D sequence (rgb.txt and depth.txt listing timestamped PNGs, depth in
/// 1/5000 m), each colour image paired with the nearest depth image within 20 ms.
///
/// Intrinsics come from the folder's own `intrinsics.json` ({"fx","fy","cx","cy"}, optional
/// "depth_units_per_metre"; `record` writes it), else from the URI (`?camera=freiburg1|2|3`
/// or `?fx=..&fy=..&cx=..&cy=..`), else from the published freiburg1/2/3 values when the folder's
/// name says which; otherwise opening fails and asks for them.
class TumSequence : public FrameSequence {
public:
    /// The largest time between a colour image and its depth image.
    static constexpr double kMaxPairGapS = 0.02;

    /// Throws SourceError naming the file and what is wrong.
    explicit TumSequence(const SourceUri& uri);

    std::string name() const override;
    std::size_t size() const override { return pairs_.size(); }
    double timestampS(std::size_t index) const override;
    bool hasDepth() const override { return true; }
    std::optional<Frame> read(std::size_t index) override;

    /// Colour images that had no depth image within kMaxPairGapS (left out).
    std::size_t unpaired() const { return unpaired_; }

private:
    std::filesystem::path folder_;
    std::vector<TumPair> pairs_;
    std::size_t unpaired_ = 0;
    CameraIntrinsics intrinsics_;
    double depthUnitsPerMetre_;
};

/// The entries of a TUM list file, sorted by time; throws SourceError naming the file and the bad
/// line.
std::vector<TumEntry> readTumList(const std::filesystem::path& file);
}  // namespace lasergrasp::core
