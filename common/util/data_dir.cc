#include "util/data_dir.h"

#include <filesystem>
#include <system_error>

// The data folder relative to an install prefix (CMAKE_INSTALL_DATADIR/vpr), set by
// cmake/VprInstall.cmake; relative, so no path of the build machine is compiled in.
#ifndef VPR_INSTALL_DATA_SUBDIR
#define VPR_INSTALL_DATA_SUBDIR "share/vpr"
#endif

namespace vpr {

namespace fs = std::filesystem;

std::string ExecutableDir() {
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  return error ? std::string() : exe.parent_path().string();
}

std::string DataDir(const std::string& subdir) {
  const fs::path exe_dir = ExecutableDir();
  const fs::path relative = fs::path(VPR_INSTALL_DATA_SUBDIR) / subdir;
  if (exe_dir.empty()) return relative.string();
  fs::path dir = exe_dir;
  for (int up = 0; up <= 4; ++up) {
    std::error_code error;
    if (fs::is_directory(dir / relative, error)) return (dir / relative).string();
    if (!dir.has_parent_path() || dir.parent_path() == dir) break;
    dir = dir.parent_path();
  }
  return (exe_dir.parent_path() / relative).string();
}

}  // namespace vpr
