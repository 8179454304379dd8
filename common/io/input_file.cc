#include "io/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "util/check.h"

namespace vpr {

namespace {

// What a non-regular file is, for the message.
const char* KindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

}  // namespace

InputFile::InputFile(const std::string& path, std::string what) : path_(path), what_(std::move(what)) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer (and ignore SIGTERM).
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd_ < 0) {
    const int e = errno;
    struct stat st;
    // A socket cannot be opened at all (ENXIO): name what it is rather than the errno.
    if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
      Fail(what_, ": is ", KindOf(st.st_mode), ", not a regular file");
    }
    Fail(what_, ": cannot open for reading: ", e == ENOENT ? std::string("the file does not exist") : std::strerror(e));
  }
  struct stat st;
  if (::fstat(fd_, &st) != 0) {
    const int e = errno;
    ::close(fd_);
    Fail(what_, ": cannot stat: ", std::strerror(e));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd_);
    Fail(what_, ": is ", KindOf(st.st_mode), ", not a regular file");
  }
  size_ = static_cast<uint64_t>(st.st_size);
}

InputFile::~InputFile() { ::close(fd_); }

void InputFile::ReadAt(uint64_t offset, void* out, size_t n) const {
  auto* p = static_cast<uint8_t*>(out);
  while (n > 0) {
    const ssize_t r = ::pread(fd_, p, n, static_cast<off_t>(offset));
    if (r < 0 && errno == EINTR) continue;
    VPR_CHECK(r >= 0, what_, ": read error at byte ", offset, ": ", std::strerror(errno));
    VPR_CHECK(r > 0, what_, ": the file ended at byte ", offset, " while ", n,
              " more bytes were expected (did it shrink while being read?)");
    p += r;
    offset += static_cast<uint64_t>(r);
    n -= static_cast<size_t>(r);
  }
}

std::vector<uint8_t> InputFile::ReadPrefix(size_t n) const {
  std::vector<uint8_t> bytes(static_cast<size_t>(std::min<uint64_t>(n, size_)));
  ReadAt(0, bytes.data(), bytes.size());
  return bytes;
}

std::vector<uint8_t> InputFile::ReadAll(uint64_t max_bytes) const {
  VPR_CHECK(size_ <= max_bytes, what_, ": ", size_, " bytes, more than the ", max_bytes,
            " bytes a file of this kind can hold (not the file it should be?)");
  std::vector<uint8_t> bytes(static_cast<size_t>(size_));
  ReadAt(0, bytes.data(), bytes.size());
  return bytes;
}

void CheckRegularFileOrAbsent(const std::string& path, const std::string& what) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) {
    VPR_CHECK(errno == ENOENT, what, " '", path, "': ", std::strerror(errno));
    return;
  }
  VPR_CHECK(S_ISREG(st.st_mode), what, " '", path, "' is ", KindOf(st.st_mode), ", not a regular file");
}

std::vector<uint8_t> ReadFileBytes(const std::string& path, uint64_t max_bytes) {
  return InputFile(path, "'" + path + "'").ReadAll(max_bytes);
}

}  // namespace vpr
