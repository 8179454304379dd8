// A readers-writer lock in which a waiting writer holds back new readers.
#pragma once

#include <mutex>
#include <shared_mutex>

namespace vpr {

// std::shared_mutex is glibc's rwlock, which prefers readers: with searches arriving faster than
// they finish, some search always holds the lock and an Add waits forever (seen with two threads
// searching in a loop). A writer here first takes the gate, so new readers queue behind it while
// the readers already in finish. Meets the Lockable and SharedLockable requirements, so
// std::unique_lock / std::shared_lock work with it.
// Thread-safety: that is its purpose; not recursive (a thread must not lock it twice).
class WriterPriorityMutex {
 public:
  void lock() {
    std::lock_guard<std::mutex> gate(gate_);
    rw_.lock();
  }
  void unlock() { rw_.unlock(); }
  void lock_shared() {
    std::lock_guard<std::mutex> gate(gate_);  // waits while a writer is queued
    rw_.lock_shared();
  }
  void unlock_shared() { rw_.unlock_shared(); }

 private:
  std::mutex gate_;
  std::shared_mutex rw_;
};

}  // namespace vpr
