// One database, one process: an exclusive flock(2) on a lock file beside the database files, taken
// before any of them is read or written. The kernel drops the lock when its holder exits or dies, so
// a crash never leaves a database locked; the file's text (pid, host, start time) only names the
// holder to whoever is refused.
#pragma once

#include <string>

namespace vpr {

// Thread-safety: immutable after construction.
class DatabaseLock {
 public:
  // Creates `lock_path` if needed and locks it without waiting; throws vpr::Error naming the database
  // (`what`), the lock file and the holder written in it (pid, host, since) when another process
  // holds it, and naming the OS reason when the file cannot be opened or locked.
  DatabaseLock(const std::string& lock_path, const std::string& what);
  // Unlocks (the file stays: removing it could let a third process lock a file no longer linked).
  ~DatabaseLock();
  DatabaseLock(const DatabaseLock&) = delete;
  DatabaseLock& operator=(const DatabaseLock&) = delete;

  const std::string& path() const { return path_; }
  // What this process wrote into the file: "pid P host H since T".
  const std::string& holder() const { return holder_; }

 private:
  std::string path_;
  std::string holder_;
  int fd_ = -1;
};

}  // namespace vpr
