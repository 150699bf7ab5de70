#include "CliOutput.h"

#include <fstream>
#include <iostream>
#include <stdexcept>

namespace lasergrasp::cli {

void writeJson(const std::string& json, const std::string& path) {
    if (path.empty() || path == "-") {
        std::cout << json << '\n' << std::flush;
        if (!std::cout) throw std::runtime_error("cannot write the report to the standard output");
        return;
    }
    std::ofstream out(path);
    out << json << '\n';
    // A full disk shows only when the buffer is written out: at the close, not at the <<.
    out.close();
    if (!out) throw std::runtime_error(path + ": cannot write the file (disk full?)");
    std::cerr << "wrote " << path << '\n';
}

}  // namespace lasergrasp::cli
