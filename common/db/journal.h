// Appending to the enrolment journal with group commit (format: docs/formats.md, "Enrolment
// journal"; records: db/journal_format.h). A record is durable — written with write(2) and flushed
// with fdatasync — before Append returns, and concurrent appenders share writes and syncs.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "db/journal_format.h"

namespace vpr {

// Writes a journal holding only `header` to `path` atomically (`path`.tmp, fsync, rename, fsync of
// the folder), replacing any file there.
void CreateJournalFile(const std::string& path, const JournalHeader& header);

// fsync of a folder, so that a rename or creation in it survives a crash.
void SyncDirectory(const std::string& directory);

// Cuts `path` to `length` bytes and flushes it (dropping a damaged journal tail).
void TruncateFile(const std::string& path, uint64_t length);

// Group commit: each Append queues its record; whichever appender finds no write in progress takes
// every queued record and writes them with one write(2); then a sync is started unless one begun
// after that write already covers it, with up to `max_syncs_in_flight` fdatasyncs at once (on the
// disks measured, overlapping syncs finish sooner than back-to-back ones). Append returns once a sync
// begun after its record was written has returned. Records land in the file in the order their
// Append calls queued them, and become durable in that order; the returned sequence numbers (1, 2, ...
// for this writer) give that order.
//
// A failed write or sync poisons the writer: that Append and every later one throw vpr::Error naming
// the file and the OS reason (after a failed fsync the kernel may have dropped the data, so a later
// success would prove nothing). A record whose Append threw may or may not be in the file.
//
// Thread-safety: Append, size_bytes and records may be called from any threads at once.
class JournalWriter {
 public:
  // Opens an existing journal for appending at its end, which must be a record boundary (a new file
  // from CreateJournalFile, or one a reader checked and cut).
  JournalWriter(const std::string& path, int max_syncs_in_flight);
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

 private:
  // Each runs with `lock` held on entry and exit, releasing it for the system call.
  void WriteQueued(std::unique_lock<std::mutex>& lock);
  void SyncWritten(std::unique_lock<std::mutex>& lock);
  void Poison(const std::string& reason);  // mutex_ held

  const std::string path_;
  const int max_syncs_in_flight_;
  int fd_ = -1;  // appends
  // One descriptor per sync in flight: the kernel reports a writeback error once per open file, so
  // overlapping syncs on one descriptor could let one succeed while another is told of the failure.
  std::vector<int> sync_fds_;
  std::vector<int> free_sync_fds_;

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::vector<uint8_t>> queue_;  // records queued, not yet written
  std::vector<uint8_t> buffer_;              // one batch, concatenated (used by the writing thread)
  uint64_t queued_ = 0;    // sequence number of the last record queued
  uint64_t written_ = 0;   // ... of the last record whose write(2) returned
  uint64_t covered_ = 0;   // ... of the last record some started sync covers
  uint64_t durable_ = 0;   // ... of the last record a finished sync covers
  bool writing_ = false;
  int syncs_in_flight_ = 0;
  uint64_t file_bytes_ = 0;
  std::string failure_;    // non-empty once poisoned
};

}  // namespace vpr
