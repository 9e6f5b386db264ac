#pragma once
// Where the tests find the bundled samples (no dependency beyond the standard library).
#include <fstream>
#include <iterator>
#include <string>

namespace debrisflow::test {

/// Path of a file under data-samples/ (DEBRISFLOW_SAMPLES is set by CMake).
inline std::string sample(const std::string& rel) { return std::string(DEBRISFLOW_SAMPLES) + "/" + rel; }

/// The whole of a file ("" when it cannot be read).
inline std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace debrisflow::test
