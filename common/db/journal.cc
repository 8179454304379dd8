#include "db/journal.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "io/byte_io.h"
#include "util/check.h"

namespace vpr {

namespace {

// write(2) through `calls` until done; false with errno set on failure.
bool WriteAll(const JournalSystemCalls& calls, int fd, const uint8_t* data, size_t size) {
  while (size > 0) {
    const ssize_t w = calls.write(fd, data, size);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      if (w == 0) errno = EIO;
      return false;
    }
    data += w;
    size -= static_cast<size_t>(w);
  }
  return true;
}

// Cuts the file behind `fd` to `length`, puts the append position there and checks the size.
bool CutTo(const JournalSystemCalls& calls, int fd, uint64_t length) {
  struct stat st;
  return calls.ftruncate(fd, static_cast<off_t>(length)) == 0 &&
         ::lseek(fd, static_cast<off_t>(length), SEEK_SET) == static_cast<off_t>(length) && ::fstat(fd, &st) == 0 &&
         static_cast<uint64_t>(st.st_size) == length;
}

bool IsFullDisk(int e) { return e == ENOSPC || e == EDQUOT; }

std::string ParentOf(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? "." : parent.string();
}

}  // namespace

void SyncDirectory(const std::string& directory) {
  const int fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY);
  VPR_CHECK(fd >= 0, "cannot open folder '", directory, "' to flush it: ", std::strerror(errno));
  const bool ok = ::fsync(fd) == 0;
  const int e = errno;
  ::close(fd);
  VPR_CHECK(ok, "cannot flush folder '", directory, "' to disk: ", std::strerror(e));
}

void CreateJournalFile(const std::string& path, const JournalHeader& header) {
  WriteFileAtomically(path, EncodeJournalHeader(header));
  SyncDirectory(ParentOf(path));
}

void TruncateFile(const std::string& path, uint64_t length) {
  const int fd = ::open(path.c_str(), O_WRONLY);
  VPR_CHECK(fd >= 0, "cannot open '", path, "' to cut it: ", std::strerror(errno));
  const bool ok = ::ftruncate(fd, static_cast<off_t>(length)) == 0 && ::fdatasync(fd) == 0;
  const int e = errno;
  ::close(fd);
  VPR_CHECK(ok, "cannot cut '", path, "' to ", length, " bytes: ", std::strerror(e));
}

JournalSystemCalls JournalSystemCalls::Real() {
  JournalSystemCalls calls;
  calls.write = [](int fd, const void* data, size_t size) { return ::write(fd, data, size); };
  calls.fdatasync = [](int fd) { return ::fdatasync(fd); };
  calls.ftruncate = [](int fd, off_t length) { return ::ftruncate(fd, length); };
  return calls;
}

JournalWriter::JournalWriter(const std::string& path, int max_syncs_in_flight, JournalSystemCalls calls)
    : path_(path), max_syncs_in_flight_(max_syncs_in_flight), calls_(std::move(calls)) {
  VPR_CHECK(max_syncs_in_flight >= 1, "journal: max_syncs_in_flight must be >= 1, got ", max_syncs_in_flight);
  fd_ = ::open(path.c_str(), O_WRONLY | O_CLOEXEC | O_NONBLOCK);
  VPR_CHECK(fd_ >= 0, "cannot open journal '", path, "' for appending: ", std::strerror(errno));
  struct stat st;
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    Fail("journal '", path, "' is not a regular file: a journal must be able to take back a failed write");
  }
  const off_t end = ::lseek(fd_, 0, SEEK_END);
  if (end < 0) {
    const int e = errno;
    ::close(fd_);
    Fail("cannot seek to the end of journal '", path, "': ", std::strerror(e));
  }
  file_bytes_ = durable_bytes_ = static_cast<uint64_t>(end);
  try {
    OpenSyncDescriptors();
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

JournalWriter::~JournalWriter() {
  // Appenders are gone by now (the owner guarantees it); whatever was acknowledged is on disk.
  CloseSyncDescriptors();
  ::close(fd_);
}

void JournalWriter::OpenSyncDescriptors() {
  for (int i = 0; i < max_syncs_in_flight_; ++i) {
    const int fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
      const int e = errno;
      CloseSyncDescriptors();
      Fail("cannot open journal '", path_, "' for syncing: ", std::strerror(e));
    }
    sync_fds_.push_back(fd);
  }
  free_sync_fds_ = sync_fds_;
}

void JournalWriter::CloseSyncDescriptors() {
  for (int fd : sync_fds_) ::close(fd);
  sync_fds_.clear();
  free_sync_fds_.clear();
}

uint64_t JournalWriter::size_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return file_bytes_;
}

uint64_t JournalWriter::records() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return written_;
}

bool JournalWriter::poisoned() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return !failure_.empty();
}

void JournalWriter::Poison(const std::string& reason) {
  if (failure_.empty()) {
    failure_ = "journal '" + path_ + "': " + reason +
               "; changes are refused until a checkpoint starts a new journal (or a restart replays this one)";
  }
  pending_.clear();  // each of them throws failure_
  changed_.notify_all();
}

void JournalWriter::RefuseFrom(uint64_t first, const std::string& reason) {
  while (!pending_.empty() && pending_.back()->first >= first) {
    pending_.back()->refused = true;
    pending_.back()->reason = reason;
    pending_.pop_back();
  }
  queue_.clear();  // queued behind the refused ones: refused too
  queued_ = first - 1;
  changed_.notify_all();
}

uint64_t JournalWriter::Append(std::vector<uint8_t> framed_record) {
  std::vector<std::vector<uint8_t>> one;
  one.push_back(std::move(framed_record));
  return AppendAll(std::move(one));
}

uint64_t JournalWriter::AppendAll(std::vector<std::vector<uint8_t>> framed_records) {
  VPR_CHECK(!framed_records.empty(), "journal '", path_, "': nothing to append");
  std::unique_lock<std::mutex> lock(mutex_);
  // Sequence numbers are handed out again after a take-back: none while one is under way.
  changed_.wait(lock, [&] { return !recovering_; });
  VPR_CHECK(failure_.empty(), failure_);
  Pending me;
  me.first = queued_ + 1;
  queued_ += framed_records.size();
  me.last = queued_;
  for (std::vector<uint8_t>& record : framed_records) queue_.push_back(std::move(record));
  pending_.push_back(&me);
  // However this returns, `me` (on this stack) is no longer pending afterwards.
  struct Forget {
    std::unique_lock<std::mutex>& lock;
    std::deque<Pending*>& pending;
    Pending* me;
    ~Forget() {
      if (!lock.owns_lock()) lock.lock();
      const auto it = std::find(pending.begin(), pending.end(), me);
      if (it != pending.end()) pending.erase(it);
    }
  } forget{lock, pending_, &me};
  for (;;) {
    if (me.refused) throw JournalRefused(me.reason);
    if (durable_ >= me.last) return me.last;
    if (!failure_.empty()) Fail(failure_);
    if (!recovering_) {
      if (written_ < me.last) {
        if (!writing_) {
          WriteQueued(lock);
          continue;
        }
      } else if (covered_ < me.last && syncs_in_flight_ < max_syncs_in_flight_) {
        SyncWritten(lock);
        continue;
      }
    }
    changed_.wait(lock);
  }
}

void JournalWriter::WriteQueued(std::unique_lock<std::mutex>& lock) {
  writing_ = true;
  std::vector<std::vector<uint8_t>> batch;
  batch.swap(queue_);
  const uint64_t first = written_ + 1, last = queued_;
  const uint64_t offset = file_bytes_;
  lock.unlock();
  // One write(2) for the whole batch: only this thread touches buffer_ while writing_ is set.
  buffer_.clear();
  for (const std::vector<uint8_t>& record : batch) buffer_.insert(buffer_.end(), record.begin(), record.end());
  const bool ok = WriteAll(calls_, fd_, buffer_.data(), buffer_.size());
  const int e = errno;
  // Take back a partial write, so that the file ends where it did: the batch is then not in it.
  const bool taken_back = ok || CutTo(calls_, fd_, offset);
  const int cut_errno = errno;
  lock.lock();
  writing_ = false;
  if (ok) {
    written_ = last;
    file_bytes_ = offset + buffer_.size();
  } else if (taken_back) {
    RefuseFrom(first, "journal '" + path_ + "': write failed: " + std::strerror(e) +
                          (IsFullDisk(e) ? " (the disk is full)" : "") +
                          "; the change was not stored (the journal was cut back to where it was); retry it" +
                          (IsFullDisk(e) ? " once there is space" : ""));
  } else {
    Poison(std::string("write failed (") + std::strerror(e) + ") and the partial write could not be taken back (" +
           std::strerror(cut_errno) + ")");
  }
  changed_.notify_all();
}

void JournalWriter::SyncWritten(std::unique_lock<std::mutex>& lock) {
  ++syncs_in_flight_;
  const int fd = free_sync_fds_.back();  // one is free: fewer than max_syncs_in_flight_ are running
  free_sync_fds_.pop_back();
  const uint64_t target = written_;  // everything whose write(2) has returned
  const uint64_t target_bytes = file_bytes_;
  const uint64_t failures_before = sync_failures_;
  covered_ = target;
  lock.unlock();
  const bool ok = calls_.fdatasync(fd) == 0;
  const int e = errno;
  lock.lock();
  free_sync_fds_.push_back(fd);
  --syncs_in_flight_;
  if (ok) {
    // A sync that began before a failed one returned proves nothing: the take-back decides.
    if (failure_.empty() && sync_failures_ == failures_before && target > durable_) {
      durable_ = target;
      durable_bytes_ = target_bytes;
      while (!pending_.empty() && pending_.front()->last <= durable_) pending_.pop_front();
    }
  } else if (failure_.empty()) {
    const std::string reason = std::string("fdatasync failed: ") + std::strerror(e);
    if (!IsFullDisk(e)) {
      Poison(reason);
    } else if (sync_failures_ == failures_before) {
      ++sync_failures_;
      RecoverFromSyncFailure(lock, reason);
    }  // else a take-back started meanwhile covers these records too
  }
  changed_.notify_all();
}

void JournalWriter::RecoverFromSyncFailure(std::unique_lock<std::mutex>& lock, const std::string& reason) {
  recovering_ = true;
  changed_.wait(lock, [&] { return (!writing_ && syncs_in_flight_ == 0) || !failure_.empty(); });
  if (!failure_.empty()) {
    recovering_ = false;
    return;
  }
  const uint64_t keep = durable_bytes_;
  lock.unlock();
  // Nothing else touches the descriptors while recovering_ is set. Fresh sync descriptors: the old
  // ones may still hold the error report, which would fail the next sync for nothing.
  bool ok = CutTo(calls_, fd_, keep);
  int e = errno;
  CloseSyncDescriptors();
  std::string reopen_error;
  try {
    OpenSyncDescriptors();
  } catch (const Error& error) {
    reopen_error = error.what();
  }
  if (ok && reopen_error.empty() && calls_.fdatasync(sync_fds_.front()) != 0) {
    // The cut reaches the disk now, or with the next sync that succeeds: no record is acknowledged
    // before one has. Only a full disk again is no reason to give up.
    e = errno;
    ok = IsFullDisk(e);
  }
  lock.lock();
  recovering_ = false;
  if (!ok || !reopen_error.empty()) {
    Poison(reason + ", and cutting the journal back to its last durable record failed: " +
           (reopen_error.empty() ? std::strerror(e) : reopen_error));
    return;
  }
  RefuseFrom(durable_ + 1, "journal '" + path_ + "': " + reason +
                               " (the disk is full); the change was not stored (the journal was cut back to its last "
                               "durable record); retry it once there is space");
  written_ = covered_ = durable_;
  file_bytes_ = keep;
  changed_.notify_all();
}

}  // namespace vpr
