// The parameter JSON: ParameterSet::fromJson(), the body of ParameterSet::load().
#include <string>

#include "params/ParameterTable.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        lasergrasp::core::ParameterSet::fromJson(
            std::string(reinterpret_cast<const char*>(data), size));
    } catch (const lasergrasp::core::ParameterError&) {  // the one error fromJson() documents
    }
    return 0;
}
