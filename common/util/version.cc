#include "util/version.h"

#ifndef VPR_VERSION
#error "VPR_VERSION, VPR_BUILD_TYPE and VPR_NATIVE_ARCH are compile definitions of this file (common/CMakeLists.txt)"
#endif

namespace vpr {

std::string VersionLine(const std::string& program) {
  const std::string build_type = VPR_BUILD_TYPE;
  return program + " " + VPR_VERSION + " (" + (build_type.empty() ? "no build type" : build_type + " build") + ", " +
         (VPR_NATIVE_ARCH ? "-march=native: for this CPU only" : "portable: no -march=native") + ")";
}

}  // namespace vpr
