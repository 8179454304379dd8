#include "io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "util/check.h"

namespace vpr {

AtomicFileWriter::AtomicFileWriter(std::string path) : path_(std::move(path)), tmp_(path_ + ".tmp") {
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  VPR_CHECK(fd_ >= 0, "cannot create '", tmp_, "': ", std::strerror(errno));
}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ < 0) return;
  ::close(fd_);
  ::unlink(tmp_.c_str());
}

void AtomicFileWriter::Write(const void* data, size_t size) {
  WriteAt(size_, data, size);
}

void AtomicFileWriter::WriteAt(uint64_t offset, const void* data, size_t size) {
  VPR_CHECK(fd_ >= 0, "'", tmp_, "' was already committed");
  VPR_CHECK(offset <= size_, "'", tmp_, "': write at ", offset, " past the end (", size_, " bytes)");
  const auto* p = static_cast<const uint8_t*>(data);
  size_t done = 0;
  while (done < size) {
    const ssize_t w = ::pwrite(fd_, p + done, size - done, static_cast<off_t>(offset + done));
    if (w < 0 && errno == EINTR) continue;
    VPR_CHECK(w > 0, "cannot write '", tmp_, "': ", w == 0 ? "no progress" : std::strerror(errno));
    done += static_cast<size_t>(w);
  }
  if (offset + size > size_) size_ = offset + size;
}

void AtomicFileWriter::Commit() {
  VPR_CHECK(fd_ >= 0, "'", tmp_, "' was already committed");
  const bool synced = ::fsync(fd_) == 0;
  const int e = errno;
  ::close(fd_);
  fd_ = -1;
  if (!synced) {
    ::unlink(tmp_.c_str());
    Fail("cannot flush '", tmp_, "' to disk: ", std::strerror(e));
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int e2 = errno;
    ::unlink(tmp_.c_str());
    Fail("cannot rename '", tmp_, "' to '", path_, "': ", std::strerror(e2));
  }
}

void WriteFileAtomically(const std::string& path, const std::vector<uint8_t>& bytes) {
  AtomicFileWriter file(path);
  file.Write(bytes.data(), bytes.size());
  file.Commit();
}

}  // namespace vpr
