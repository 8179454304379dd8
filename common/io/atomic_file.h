// A file written in pieces and put in place whole: bytes go to `path`.tmp, Commit flushes it to disk
// and renames it over `path`, so a reader (or a crash) never sees half a file. Writing only reaches
// the page cache (fast); Commit is where the disk is waited for, so a caller can write under a lock
// and commit after releasing it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace vpr {

class AtomicFileWriter {
 public:
  // Creates (or truncates) `path`.tmp; throws vpr::Error naming it when it cannot.
  explicit AtomicFileWriter(std::string path);
  // Without Commit, `path`.tmp is removed and `path` is left as it was.
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  // Appends; throws vpr::Error naming the file and the OS reason.
  void Write(const void* data, size_t size);
  // Overwrites bytes already written, from `offset` (e.g. a header patched at the end).
  void WriteAt(uint64_t offset, const void* data, size_t size);
  uint64_t size() const { return size_; }

  // fsync, then rename over the final path (the caller syncs the folder when the rename itself must
  // survive a crash). Throws vpr::Error naming the file, removing the .tmp.
  void Commit();

  const std::string& path() const { return path_; }

 private:
  std::string path_, tmp_;
  int fd_ = -1;
  uint64_t size_ = 0;
};

// Writes `bytes` through an AtomicFileWriter and commits it.
void WriteFileAtomically(const std::string& path, const std::vector<uint8_t>& bytes);

}  // namespace vpr
