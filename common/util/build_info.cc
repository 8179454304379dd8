#include "util/build_info.h"

// Set by cmake/VprInstall.cmake on this file only (so a version bump recompiles one file).
#ifndef VPR_VERSION
#define VPR_VERSION "unknown"
#endif
#ifndef VPR_BUILD_TYPE
#define VPR_BUILD_TYPE "unknown"
#endif
#ifndef VPR_NATIVE_ARCH
#define VPR_NATIVE_ARCH 0
#endif

namespace vpr {

BuildInfo GetBuildInfo() {
  BuildInfo info;
  info.version = VPR_VERSION;
  info.build_type = VPR_BUILD_TYPE;
  info.native_arch = VPR_NATIVE_ARCH != 0;
#if defined(__clang__)
  info.compiler = "Clang " __clang_version__;
#elif defined(__GNUC__)
  info.compiler = "GCC " __VERSION__;
#else
  info.compiler = "unknown compiler";
#endif
  return info;
}

std::string VersionLine(const std::string& program) {
  const BuildInfo info = GetBuildInfo();
  return program + " " + info.version + " (" + info.build_type + ", " + info.compiler + ", " +
         (info.native_arch ? "-march=native" : "portable: no -march=native") + ")";
}

}  // namespace vpr
