// Appending to the enrolment journal with group commit (format: docs/formats.md, "Enrolment
// journal"; records: db/journal_format.h). A record is durable — written with write(2) and flushed
// with fdatasync — before Append returns, and concurrent appenders share writes and syncs.
#pragma once

#include <sys/types.h>

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "db/journal_format.h"
#include "util/check.h"

namespace vpr {

// Writes a journal holding only `header` to `path` atomically (`path`.tmp, fsync, rename, fsync of
// the folder), replacing any file there.
void CreateJournalFile(const std::string& path, const JournalHeader& header);

// fsync of a folder, so that a rename or creation in it survives a crash.
void SyncDirectory(const std::string& directory);

// Cuts `path` to `length` bytes and flushes it (dropping a damaged journal tail).
void TruncateFile(const std::string& path, uint64_t length);

// An append that was refused with nothing of it left in the file (the writer took back what it had
// written and checked the file's size): the change can be retried, and its ids handed out again. (A
// crash before the next successful sync may bring a refused record back from the disk; no record
// is acknowledged before such a sync, so none can collide with it.)
class JournalRefused : public Error {
 public:
  using Error::Error;
};

// The system calls through which the writer changes the file; a test replaces them to fail on
// demand (a full disk, an I/O error). Each behaves as the system call: -1 with errno on failure.
struct JournalSystemCalls {
  std::function<ssize_t(int fd, const void* data, size_t size)> write;
  std::function<int(int fd)> fdatasync;
  std::function<int(int fd, off_t length)> ftruncate;
  static JournalSystemCalls Real();
};

// Group commit: each Append queues its record; whichever appender finds no write in progress takes
// every queued record and writes them with one write(2); then a sync is started unless one begun
// after that write already covers it, with up to `max_syncs_in_flight` fdatasyncs at once (on the
// disks measured, overlapping syncs finish sooner than back-to-back ones). Append returns once a sync
// begun after its record was written has returned. Records land in the file in the order their
// Append calls queued them, and become durable in that order; the returned sequence numbers (1, 2, ...
// for this writer) give that order, without gaps: a refused append's numbers are used again.
//
// Failures (docs/formats.md, "Writing"):
// - a write(2) that fails (a full disk: ENOSPC, EDQUOT; or any other reason) is taken back: the file
//   is cut to where the batch began and its size checked. That batch and every record queued behind
//   it are refused with JournalRefused; the writer stays usable, so appends succeed again once there
//   is space.
// - an fdatasync that reports ENOSPC or EDQUOT: once no write or sync is in flight, the file is cut
//   back to the last record a successful sync covered, and synced again through fresh descriptors
//   (so that the kernel's once-per-descriptor error report cannot fail a later sync spuriously; a
//   full disk again there leaves the cut to the next successful sync).
//   Every record written since that sync is refused with JournalRefused; the writer stays usable.
// - any other failed sync (EIO: after it the kernel may have dropped the data, and a later success
//   would prove nothing), or a take-back that fails, poisons the writer: that Append and every later
//   one throw vpr::Error naming the file and the OS reason, and a record whose Append threw this way
//   may or may not be in the file.
//
// Thread-safety: Append, size_bytes and records may be called from any threads at once.
class JournalWriter {
 public:
  // Opens an existing journal (a regular file) for appending at its end, which must be a record
  // boundary (a new file from CreateJournalFile, or one a reader checked and cut).
  JournalWriter(const std::string& path, int max_syncs_in_flight,
                JournalSystemCalls calls = JournalSystemCalls::Real());
  ~JournalWriter();
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;

  // Appends one framed record (EncodeJournalRecord) and returns its sequence number once it is on
  // disk.
  uint64_t Append(std::vector<uint8_t> framed_record);
  // Appends several records, consecutive in the file, and returns the sequence number of the last
  // (the first is that minus records.size() - 1) once all are on disk. At least one record.
  uint64_t AppendAll(std::vector<std::vector<uint8_t>> framed_records);

  // Bytes in the file, header included, and records appended through this writer (durable or not).
  uint64_t size_bytes() const;
  uint64_t records() const;
  const std::string& path() const { return path_; }
  // Whether a failure left the file in an unknown state (every append is refused).
  bool poisoned() const;

 private:
  // One AppendAll waiting for its records [first, last] to be durable, or refused.
  struct Pending {
    uint64_t first = 0, last = 0;
    bool refused = false;
    std::string reason;
  };
  // Each runs with `lock` held on entry and exit, releasing it for the system calls.
  void WriteQueued(std::unique_lock<std::mutex>& lock);
  void SyncWritten(std::unique_lock<std::mutex>& lock);
  void RecoverFromSyncFailure(std::unique_lock<std::mutex>& lock, const std::string& reason);
  // Refuses every pending append from sequence `first` on and forgets them (mutex_ held).
  void RefuseFrom(uint64_t first, const std::string& reason);
  void Poison(const std::string& reason);  // mutex_ held
  void OpenSyncDescriptors();              // mutex_ held, none in use
  void CloseSyncDescriptors();

  const std::string path_;
  const int max_syncs_in_flight_;
  const JournalSystemCalls calls_;
  int fd_ = -1;  // appends
  // One descriptor per sync in flight: the kernel reports a writeback error once per open file, so
  // overlapping syncs on one descriptor could let one succeed while another is told of the failure.
  std::vector<int> sync_fds_;
  std::vector<int> free_sync_fds_;

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::vector<uint8_t>> queue_;  // records queued, not yet written
  std::deque<Pending*> pending_;             // appends not yet durable nor refused, in sequence order
  std::vector<uint8_t> buffer_;              // one batch, concatenated (used by the writing thread)
  uint64_t queued_ = 0;    // sequence number of the last record queued
  uint64_t written_ = 0;   // ... of the last record whose write(2) returned
  uint64_t covered_ = 0;   // ... of the last record some started sync covers
  uint64_t durable_ = 0;   // ... of the last record a finished sync covers
  uint64_t file_bytes_ = 0;     // end of the last record written
  uint64_t durable_bytes_ = 0;  // end of the last durable record
  bool writing_ = false;
  bool recovering_ = false;     // a failed sync is being taken back: nothing new starts
  uint64_t sync_failures_ = 0;  // a sync that began before a failure proves nothing once it returns
  int syncs_in_flight_ = 0;
  std::string failure_;    // non-empty once poisoned
};

}  // namespace vpr
