// Where the programs find the data they ship with (DDS profiles, model specs): beside their own
// install prefix, so an installed copy works wherever it was installed or unpacked and nothing
// points into the source tree (docs/deployment.md, "Installed layout"). Environment variables
// (VPR_DDS_PROFILES, VPR_MODEL_SPECS) override it; their callers check those first.
#pragma once

#include <string>

namespace vpr {

// The running executable's folder (from /proc/self/exe); "" when it cannot be read.
std::string ExecutableDir();

// The folder share/vpr/SUBDIR nearest above the running executable: <prefix>/bin/vpr finds
// <prefix>/share/vpr/SUBDIR (installed), <build>/matcher/vpr-matcher finds <build>/share/vpr/SUBDIR
// (the build tree's links to the source's deploy/ folders, made by cmake/VprInstall.cmake). Looks
// at most 4 folders up. Then share/vpr/SUBDIR of the prefix configured at build time
// (CMAKE_INSTALL_PREFIX), for programs linking the library from elsewhere. When none exists, the installed place <exe>/../share/vpr/SUBDIR, so that the
// caller's "not found" error names where the file was expected.
std::string DataDir(const std::string& subdir);

}  // namespace vpr
