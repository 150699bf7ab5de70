#include "cloud/CameraGridSearch.h"

namespace lasergrasp::core {

CameraGridSearch::CameraGridSearch(const CameraIntrinsics& intrinsics, int stride) {
    const float s = float(std::max(1, stride));
    // Grid pixel u shows image pixel s * u: u = (fx x / z + cx) / s.
    gridCamera_ << float(intrinsics.fx) / s, 0.0f, float(intrinsics.cx) / s,  //
        0.0f, float(intrinsics.fy) / s, float(intrinsics.cy) / s,            //
        0.0f, 0.0f, 1.0f;
}

void CameraGridSearch::setInputCloud(const PointCloudConstPtr& cloud,
                                     const pcl::IndicesConstPtr& indices) {
    // The base's setInputCloud() would estimate the projection, and print an error for every
    // frame whose estimate fails: its mask is set here as it sets it, without the estimate.
    input_ = cloud;
    indices_ = indices;
    if (indices_ && !indices_->empty()) {
        mask_.assign(input_->size(), 0);
        for (const auto i : *indices_) mask_[std::size_t(i)] = 1;
    } else {
        mask_.assign(input_->size(), 1);
    }
    // The points are in the camera frame: the projection is K [I | 0].
    projection_matrix_.setZero();
    projection_matrix_.topLeftCorner<3, 3>() = gridCamera_;
    KR_ = gridCamera_;
    KR_KRT_ = KR_ * KR_.transpose();
}

}  // namespace lasergrasp::core
