// What every fuzz target shares: the libFuzzer entry point's signature, and a rule: a reader may
// refuse any input with vpr::Error (that is its job), never crash, hang, leak or allocate beyond
// its bounds (AddressSanitizer, UndefinedBehaviorSanitizer and libFuzzer's -rss_limit_mb watch).
#pragma once

#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "util/check.h"

#define VPR_FUZZ_TARGET extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)

namespace vpr::fuzz {

// Runs `f`; a vpr::Error is an accepted outcome (the input was refused with a message).
template <typename F>
void Refusable(F&& f) {
  try {
    f();
  } catch (const vpr::Error&) {
  }
}

// An anonymous in-memory file holding `size` bytes, for the readers that take a path: open it as
// path(). Gone when this object is.
class MemoryFile {
 public:
  MemoryFile(const uint8_t* data, size_t size) : fd_(::memfd_create("vpr-fuzz", MFD_CLOEXEC)) {
    for (size_t done = 0; fd_ >= 0 && done < size;) {
      const ssize_t w = ::write(fd_, data + done, size - done);
      if (w <= 0) break;
      done += static_cast<size_t>(w);
    }
  }
  ~MemoryFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  MemoryFile(const MemoryFile&) = delete;
  MemoryFile& operator=(const MemoryFile&) = delete;
  bool ok() const { return fd_ >= 0; }
  std::string path() const { return "/proc/self/fd/" + std::to_string(fd_); }

 private:
  int fd_;
};

}  // namespace vpr::fuzz
