#include "params/InputLimitParameters.h"

namespace lasergrasp::core {

InputLimits inputLimitsFrom(const ParameterSet& params) {
    InputLimits limits;
    limits.textFileMib = params.get(param::io_limits_text_file_mib);
    limits.jsonDepth = params.get(param::io_limits_json_depth);
    limits.meshFileMib = params.get(param::io_limits_mesh_file_mib);
    limits.pcdFileMib = params.get(param::io_limits_pcd_file_mib);
    limits.cloudPoints = params.get(param::io_limits_cloud_points);
    limits.cloudMib = params.get(param::io_limits_cloud_mib);
    return limits;
}

}  // namespace lasergrasp::core
