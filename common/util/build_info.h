// What this binary is: the version and how it was built, for `--version` and bug reports (a binary
// built with -march=native may not run on another CPU, so that setting is part of the answer).
#pragma once

#include <string>

namespace vpr {

struct BuildInfo {
  std::string version;     // the project version (CMake project(VERSION)), e.g. "0.1.0"
  std::string build_type;  // CMAKE_BUILD_TYPE, e.g. "Release"
  bool native_arch = false;  // built with -march=native (VPR_NATIVE_ARCH): runs only on CPUs like the build machine's
  std::string compiler;    // compiler and its version, e.g. "GCC 12.2.0"
};

BuildInfo GetBuildInfo();

// One line for `PROGRAM --version`: "PROGRAM 0.1.0 (Release, GCC 12.2.0, -march=native)" or
// "(..., portable: no -march=native)".
std::string VersionLine(const std::string& program);

}  // namespace vpr
