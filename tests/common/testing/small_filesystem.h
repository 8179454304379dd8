// A small filesystem to fill up in a test: a tmpfs of a given size mounted over a folder, in a mount
// namespace of the test process's own (nothing outside the process sees it; it goes with the process,
// and with the children it starts). Needs the privilege to create mount namespaces; where the kernel
// refuses, available() is false and why() says so (the test then skips).
#pragma once

#include <sched.h>
#include <sys/mount.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace vpr::testing {

class SmallFilesystem {
 public:
  SmallFilesystem(const std::string& mount_point, size_t bytes) : mount_point_(mount_point) {
    std::filesystem::create_directories(mount_point);
    if (::unshare(CLONE_NEWNS) != 0) {
      why_ = std::string("cannot create a mount namespace: ") + std::strerror(errno);
      return;
    }
    // Private from here on: the mount below propagates nowhere.
    if (::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0) {
      why_ = std::string("cannot make the mounts private: ") + std::strerror(errno);
      return;
    }
    const std::string size = "size=" + std::to_string(bytes);
    if (::mount("tmpfs", mount_point.c_str(), "tmpfs", MS_NOSUID | MS_NODEV, size.c_str()) != 0) {
      why_ = std::string("cannot mount a tmpfs: ") + std::strerror(errno);
      return;
    }
    mounted_ = true;
  }
  ~SmallFilesystem() {
    if (mounted_) ::umount2(mount_point_.c_str(), MNT_DETACH);
  }
  SmallFilesystem(const SmallFilesystem&) = delete;
  SmallFilesystem& operator=(const SmallFilesystem&) = delete;

  bool available() const { return mounted_; }
  const std::string& why() const { return why_; }

  // Writes a filler file until the filesystem is full; Free() removes it.
  void Fill() {
    std::ofstream out(Filler(), std::ios::binary | std::ios::app);
    const std::vector<char> block(4096, 'x');
    while (out.write(block.data(), static_cast<std::streamsize>(block.size())) && out.flush()) {
    }
    // The last partial block: byte by byte.
    out.clear();
    while (out.put('x') && out.flush()) {
    }
  }
  void Free() { std::filesystem::remove(Filler()); }

 private:
  std::string Filler() const { return mount_point_ + "/filler"; }
  std::string mount_point_;
  std::string why_;
  bool mounted_ = false;
};

}  // namespace vpr::testing
