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

#include "io/byte_io.h"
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

// Puts a little-endian u32 at `at` (when it fits).
inline void PutU32(std::vector<uint8_t>& b, size_t at, uint32_t v) {
  if (at + 4 > b.size()) return;
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<uint8_t>(v >> (8 * i));
}

// The same bytes with the trailing CRC-32 recomputed: most mutations break the checksum, and a file
// whose checksum fails is refused before anything behind it is parsed. Each target runs its input as
// is and resealed, so the fuzzer reaches the parsing behind the checksum too.
inline std::vector<uint8_t> ResealTrailingCrc(std::vector<uint8_t> b) {
  if (b.size() >= 4) PutU32(b, b.size() - 4, Crc32(b.data(), b.size() - 4));
  return b;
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
