// Opening a file for reading without trusting it: anything but a regular file is refused (a FIFO
// blocks in open(), /dev/zero never ends), and a reader fetches the magic and header first, checks
// them and the file size, and only then reads the rest (a 1 GiB file of the wrong kind is never read
// whole).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace vpr {

// No limit for ReadAll / ReadFileBytes.
constexpr uint64_t kNoSizeLimit = UINT64_MAX;

// Thread-safety: ReadAt may be called from several threads (pread); the rest is immutable.
class InputFile {
 public:
  // Opens `path` (O_NONBLOCK, so that a FIFO cannot hang the open) and refuses a folder, FIFO,
  // device or socket. Errors start with `what` (e.g. "vocabulary 'v.vocab'").
  InputFile(const std::string& path, std::string what);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  uint64_t size() const { return size_; }
  const std::string& what() const { return what_; }
  const std::string& path() const { return path_; }

  // `n` bytes from `offset`; throws vpr::Error naming the file when it cannot be read or ends first.
  void ReadAt(uint64_t offset, void* out, size_t n) const;
  // The first min(n, size()) bytes.
  std::vector<uint8_t> ReadPrefix(size_t n) const;
  // The whole file; refused (naming both sizes) when it is larger than `max_bytes`.
  std::vector<uint8_t> ReadAll(uint64_t max_bytes = kNoSizeLimit) const;

 private:
  std::string path_, what_;
  int fd_ = -1;
  uint64_t size_ = 0;
};

// Throws vpr::Error starting with `what` unless `path` is missing or a regular file: for paths a
// program will create or read later (e.g. --database), refused before anything blocks on them.
void CheckRegularFileOrAbsent(const std::string& path, const std::string& what);

// Whole-file helper over InputFile; errors name the path.
std::vector<uint8_t> ReadFileBytes(const std::string& path, uint64_t max_bytes = kNoSizeLimit);

}  // namespace vpr
