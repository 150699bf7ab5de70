#pragma once

#include <memory>
#include <vector>

#include "cloud/CloudTypes.h"
#include "params/ParameterTable.h"

namespace lasergrasp::core {

/// Splits one Euclidean cluster into locally convex parts with PCL's LCCP on supervoxels
/// (Stein et al., CVPR 2014), so that objects that touch or stand on one another come apart
/// where their surfaces meet in a concave edge. Parts of fewer than
/// cloud.split.min_segment_supervoxels supervoxels merge back into a neighbour, so that a cup's
/// handle or a toy's arm stays with its object. Only clusters of at least
/// cloud.split.min_cluster_points are split: a smaller one is about the size of one of the
/// paper's household objects, whose handles, necks and bends are concave too. Returns the cluster
/// itself, unsplit, when splitting is off, the cluster is small, or it is one convex part.
std::vector<std::shared_ptr<CloudXYZRGB>> splitConvex(const std::shared_ptr<CloudXYZRGB>& cluster,
                                                      const ParameterSet& params);

}  // namespace lasergrasp::core
