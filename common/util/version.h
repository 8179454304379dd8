// What --version prints: the release, the build type and whether the binary was optimised for the
// build machine's CPU (-march=native: it may not run on another CPU). Set by CMake (common/CMakeLists.txt).
#pragma once

#include <string>

namespace vpr {

// e.g. "vpr-matcher 0.1.0 (Release build, -march=native)".
std::string VersionLine(const std::string& program);

}  // namespace vpr
