#include "db/database_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

#include "util/check.h"

namespace vpr {

namespace {

// The holder as recorded in the file (its first line), or why it cannot be told.
std::string RecordedHolder(int fd) {
  char text[512];
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  if (n <= 0) return "a process that has not written its name yet";
  std::string s(text, static_cast<size_t>(n));
  const size_t end = s.find('\n');
  if (end != std::string::npos) s.resize(end);
  return s;
}

std::string NowUtc() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

DatabaseLock::DatabaseLock(const std::string& lock_path, const std::string& what) : path_(lock_path) {
  // O_NOFOLLOW | O_NONBLOCK: a symlink or FIFO planted as the lock file is refused, never followed or waited on.
  fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK, 0644);
  VPR_CHECK(fd_ >= 0, what, ": cannot open lock file '", lock_path, "': ", std::strerror(errno));
  struct stat st;
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    Fail(what, ": lock file '", lock_path, "' is not a regular file");
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    const std::string holder = e == EWOULDBLOCK ? RecordedHolder(fd_) : "";
    ::close(fd_);
    VPR_CHECK(e != EWOULDBLOCK, what, " is in use by another process (", holder, "; lock file '", lock_path,
              "'): one database is served by one matcher; stop that one first, or give this one another --database");
    Fail(what, ": cannot lock '", lock_path, "': ", std::strerror(e));
  }
  char host[256] = "unknown";
  ::gethostname(host, sizeof host - 1);
  holder_ = "pid " + std::to_string(::getpid()) + " host " + host + " since " + NowUtc();
  const std::string line = holder_ + "\n";
  // Best effort: the lock is what excludes; the text only names the holder.
  if (::ftruncate(fd_, 0) == 0) {
    const ssize_t w = ::pwrite(fd_, line.data(), line.size(), 0);
    (void)w;
  }
}

DatabaseLock::~DatabaseLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the flock
}

}  // namespace vpr
