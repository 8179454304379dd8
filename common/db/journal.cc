#include "db/journal.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "io/byte_io.h"
#include "util/check.h"

namespace vpr {

namespace {

// write(2) until done; false with errno set on failure.
bool WriteAll(int fd, const uint8_t* data, size_t size) {
  while (size > 0) {
    const ssize_t w = ::write(fd, data, size);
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

JournalWriter::JournalWriter(const std::string& path, int max_syncs_in_flight)
    : path_(path), max_syncs_in_flight_(max_syncs_in_flight) {
  VPR_CHECK(max_syncs_in_flight >= 1, "journal: max_syncs_in_flight must be >= 1, got ", max_syncs_in_flight);
  fd_ = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  VPR_CHECK(fd_ >= 0, "cannot open journal '", path, "' for appending: ", std::strerror(errno));
  const off_t end = ::lseek(fd_, 0, SEEK_END);
  if (end < 0) {
    const int e = errno;
    ::close(fd_);
    Fail("cannot seek to the end of journal '", path, "': ", std::strerror(e));
  }
  file_bytes_ = static_cast<uint64_t>(end);
  for (int i = 0; i < max_syncs_in_flight; ++i) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
      const int e = errno;
      for (int open_fd : sync_fds_) ::close(open_fd);
      ::close(fd_);
      Fail("cannot open journal '", path, "' for syncing: ", std::strerror(e));
    }
    sync_fds_.push_back(fd);
  }
  free_sync_fds_ = sync_fds_;
}

JournalWriter::~JournalWriter() {
  // Appenders are gone by now (the owner guarantees it); whatever was acknowledged is on disk.
  for (int fd : sync_fds_) ::close(fd);
  ::close(fd_);
}

uint64_t JournalWriter::size_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return file_bytes_;
}

uint64_t JournalWriter::records() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return written_;
}

void JournalWriter::Poison(const std::string& reason) {
  if (failure_.empty()) {
    failure_ = "journal '" + path_ + "': " + reason +
               "; changes are refused until a checkpoint starts a new journal (or a restart replays this one)";
  }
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
  VPR_CHECK(failure_.empty(), failure_);
  queued_ += framed_records.size();
  const uint64_t seq = queued_;
  for (std::vector<uint8_t>& record : framed_records) queue_.push_back(std::move(record));
  for (;;) {
    if (durable_ >= seq) return seq;
    if (!failure_.empty()) Fail(failure_);
    if (written_ < seq) {
      if (!writing_) {
        WriteQueued(lock);
        continue;
      }
    } else if (covered_ < seq && syncs_in_flight_ < max_syncs_in_flight_) {
      SyncWritten(lock);
      continue;
    }
    changed_.wait(lock);
  }
}

void JournalWriter::WriteQueued(std::unique_lock<std::mutex>& lock) {
  writing_ = true;
  std::vector<std::vector<uint8_t>> batch;
  batch.swap(queue_);
  const uint64_t last = queued_;
  const uint64_t offset = file_bytes_;
  lock.unlock();
  // One write(2) for the whole batch: only this thread touches buffer_ while writing_ is set.
  buffer_.clear();
  for (const std::vector<uint8_t>& record : batch) buffer_.insert(buffer_.end(), record.begin(), record.end());
  const bool ok = WriteAll(fd_, buffer_.data(), buffer_.size());
  const int e = errno;
  if (!ok) {
    // Take back a partial write so the file still ends at a record boundary (best effort: the
    // writer is poisoned either way, and a reader would cut the torn record).
    if (::ftruncate(fd_, static_cast<off_t>(offset)) == 0) ::lseek(fd_, static_cast<off_t>(offset), SEEK_SET);
  }
  lock.lock();
  writing_ = false;
  if (ok) {
    written_ = last;
    file_bytes_ = offset + buffer_.size();
  } else {
    Poison(std::string("write failed: ") + std::strerror(e));
  }
  changed_.notify_all();
}

void JournalWriter::SyncWritten(std::unique_lock<std::mutex>& lock) {
  ++syncs_in_flight_;
  const int fd = free_sync_fds_.back();  // one is free: fewer than max_syncs_in_flight_ are running
  free_sync_fds_.pop_back();
  const uint64_t target = written_;  // everything whose write(2) has returned
  covered_ = target;
  lock.unlock();
  const bool ok = ::fdatasync(fd) == 0;
  const int e = errno;
  lock.lock();
  free_sync_fds_.push_back(fd);
  --syncs_in_flight_;
  if (!ok) {
    Poison(std::string("fdatasync failed: ") + std::strerror(e));
  } else if (failure_.empty() && target > durable_) {
    durable_ = target;
  }
  changed_.notify_all();
}

}  // namespace vpr
