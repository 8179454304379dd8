#include "util/data_dir.h"

#include <filesystem>
#include <system_error>

// The data folder relative to an install prefix (CMAKE_INSTALL_DATADIR/vpr), set by
// cmake/VprInstall.cmake; relative, so no path of the build machine is compiled in.
#ifndef VPR_INSTALL_DATA_SUBDIR
#define VPR_INSTALL_DATA_SUBDIR "share/vpr"
#endif
// The same under the prefix configured at build time (CMAKE_INSTALL_PREFIX): for programs that
// link the library from elsewhere (a ROS 2 node using vpr::client); "" = none.
#ifndef VPR_INSTALL_FULL_DATA_DIR
#define VPR_INSTALL_FULL_DATA_DIR ""
#endif

namespace vpr {

namespace fs = std::filesystem;

std::string ExecutableDir() {
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  return error ? std::string() : exe.parent_path().string();
}

std::string DataDir(const std::string& subdir) {
  const fs::path relative = fs::path(VPR_INSTALL_DATA_SUBDIR) / subdir;
  std::error_code error;
  const fs::path exe_dir = ExecutableDir();
  fs::path dir = exe_dir;
  for (int up = 0; !dir.empty() && up <= 4; ++up) {
    if (fs::is_directory(dir / relative, error)) return (dir / relative).string();
    if (dir.parent_path() == dir) break;
    dir = dir.parent_path();
  }
  const std::string configured_root = VPR_INSTALL_FULL_DATA_DIR;
  const fs::path configured = fs::path(configured_root) / subdir;
  if (!configured_root.empty() && fs::is_directory(configured, error)) return configured.string();
  return exe_dir.empty() ? relative.string() : (exe_dir.parent_path() / relative).string();
}

}  // namespace vpr
