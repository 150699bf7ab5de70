// The PCD reader path of find-model and eval-segmentation: readPcdChecked() with binary_compressed
// allowed (the widest of its callers' requirements), then the conversion every caller makes.
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "FuzzSupport.h"
#include "io/CheckedPcd.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    // PCL's messages about each bad header would take most of the run's time.
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = lasergrasp::fuzz::writeScratchFile("cloud.pcd", data, size);
    lasergrasp::core::PcdRequirements need;
    need.allowCompressed = true;
    try {
        pcl::PointCloud<pcl::PointXYZ> cloud;
        pcl::fromPCLPointCloud2(lasergrasp::core::readPcdChecked(path, need), cloud);
    } catch (const lasergrasp::core::PcdError&) {  // the one error readPcdChecked() documents
    }
    return 0;
}
