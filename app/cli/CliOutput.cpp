#include "CliOutput.h"

#include <fstream>
#include <iostream>
#include <stdexcept>

namespace lasergrasp::cli {

void writeJson(const std::string& json, const std::string& path) {
    if (path.empty() || path == "-") {
        std::cout << json << '\n';
        return;
    }
    std::ofstream out(path);
    out << json << '\n';
    if (!out) throw std::runtime_error(path + ": cannot write the file");
    std::cerr << "wrote " << path << '\n';
}

}  // namespace lasergrasp::cli
