// Reading the enrolment journal (docs/formats.md, "Enrolment journal"): records in file order. A
// damaged record does not end the reading: the reader resynchronises on the next valid record and
// describes the damaged bytes in between, so that whoever replays the journal can tell a torn tail
// (cut safely) from damage with intact records after it (never cut silently).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "db/journal_format.h"
#include "io/input_file.h"

namespace vpr {

// A stretch of bytes that holds no valid record: from the first byte of a record that fails to read
// to the first byte of the next valid record, or to the end of the file.
struct JournalDamage {
  enum class Kind {
    kTornTail,     // proven torn: the last record's frame or payload runs past the end of the file and no
                   // valid record starts anywhere after its first byte (an append cut by a crash)
    kDamagedTail,  // nothing valid follows, but the bytes are not a cut-short record (a complete record with
                   // a bad checksum, an impossible length, bytes that do not decode): not provably torn
    kMiddle,       // valid records follow it
  };
  Kind kind = Kind::kTornTail;
  uint64_t offset = 0;  // first byte of the damaged record
  uint64_t end = 0;     // first byte of the next valid record (kMiddle), or the file size
  // The damaged record's own length field leads exactly to the next valid record: one record lost.
  bool one_record = false;
  std::string reason;   // e.g. "CRC mismatch (stored 0x..., computed 0x...)"

  uint64_t bytes() const { return end - offset; }
  bool torn() const { return kind == Kind::kTornTail; }
  // One line naming the file, the offset, the reason and what the bytes are.
  std::string Describe(const std::string& path) const;
};

// Reads a journal file record by record, through a bounded window (never the whole file at once).
// Thread-safety: one reader per thread.
class JournalReader {
 public:
  // Opens `path` (a regular file) and reads its header; throws vpr::Error naming the file when it
  // cannot be opened or its header is short, foreign, of another version or corrupt.
  explicit JournalReader(const std::string& path);

  const JournalHeader& header() const { return header_; }
  const std::string& path() const { return path_; }
  uint64_t file_size() const { return file_->size(); }
  uint64_t header_length() const { return header_length_; }

  // The next valid record (and its first byte in `offset`), or false at the end of the file. Damage
  // on the way is skipped and appended to damages(); the records after it are returned as usual.
  bool Next(JournalRecord* record, uint64_t* offset = nullptr);
  const std::vector<JournalDamage>& damages() const { return damages_; }
  // End of the last valid record read so far (the header's end before the first).
  uint64_t good_length() const { return good_length_; }
  // Valid records read so far.
  uint64_t records() const { return records_; }

 private:
  enum class Status { kOk, kFrameCut, kPayloadCut, kTooLong, kBadCrc, kUndecodable };
  struct Probe {
    Status status = Status::kOk;
    uint32_t length = 0;  // the frame's length field (when the frame was whole)
    std::string reason;
  };
  // Reads the record at `offset` (decoded into `record` when kOk).
  Probe ProbeAt(uint64_t offset, JournalRecord* record);
  // Whether a valid record starts at `offset`, with cheap checks of the frame first.
  bool ValidAt(uint64_t offset, JournalRecord* record);
  // The damage starting at `offset`, where `probe` failed: up to the next valid record, or the end.
  JournalDamage Resynchronise(uint64_t offset, const Probe& probe);
  // `n` bytes at `offset` (within the file), valid until the next call.
  const uint8_t* Bytes(uint64_t offset, size_t n);

  std::string path_;
  std::unique_ptr<InputFile> file_;
  JournalHeader header_;
  uint64_t header_length_ = 0;
  uint64_t max_payload_ = 0;
  uint64_t offset_ = 0;       // where the next record is looked for
  uint64_t good_length_ = 0;
  uint64_t records_ = 0;
  std::vector<JournalDamage> damages_;
  std::vector<uint8_t> window_;
  uint64_t window_offset_ = 0;
};

}  // namespace vpr
