// Reading the enrolment journal back (docs/formats.md, "Enrolment journal"): records in file order,
// stopping at the first damaged one, and replaying them over a database loaded from its snapshot.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "db/journal_format.h"
#include "db/reference_database.h"

namespace vpr {

// Where and why a journal stops being readable. Everything from `offset` to the end is dropped.
struct JournalDamage {
  uint64_t offset = 0;         // first byte of the damaged record
  uint64_t dropped_bytes = 0;  // from offset to the end of the file
  bool torn = false;           // the record runs past the end of the file (an interrupted append)
  std::string reason;          // e.g. "CRC mismatch (stored 0x..., computed 0x...)"
  std::string message;         // one line for the log: file, offset, reason, bytes dropped
};

// Reads a journal file record by record without loading it whole.
// Thread-safety: one reader per thread.
class JournalReader {
 public:
  // Opens `path` and reads its header; throws vpr::Error naming the file when it cannot be opened or
  // its header is short, foreign, of another version or corrupt (nothing is cut in that case).
  explicit JournalReader(const std::string& path);
  ~JournalReader();
  JournalReader(const JournalReader&) = delete;
  JournalReader& operator=(const JournalReader&) = delete;

  const JournalHeader& header() const { return header_; }
  const std::string& path() const { return path_; }

  // The next record, or false at the end of the file or at the first damaged record (then
  // damage() says what and where; nothing past it is ever returned).
  bool Next(JournalRecord* record);
  const std::optional<JournalDamage>& damage() const { return damage_; }
  // End of the last good record read so far (the header's end before the first).
  uint64_t good_length() const { return good_length_; }
  uint64_t file_size() const { return file_size_; }

 private:
  bool Read(uint64_t offset, void* out, size_t size);
  bool Damaged(bool torn, std::string reason);  // sets damage_; returns false

  std::string path_;
  int fd_ = -1;
  uint64_t file_size_ = 0;
  JournalHeader header_;
  uint64_t good_length_ = 0;
  std::optional<JournalDamage> damage_;
  std::vector<uint8_t> payload_;
};

// What replaying a journal did.
struct JournalReplay {
  JournalHeader header;
  bool stale = false;          // the snapshot already holds every record: nothing applied (see below)
  uint64_t records = 0;        // good records read
  uint64_t adds = 0;           // ADDs restored
  uint64_t skipped_adds = 0;   // ADDs whose id the database already held
  uint64_t removals = 0;       // REMOVE records that removed a reference (absent ids are no-ops)
  uint64_t source_removals = 0;  // references removed by REMOVE_SOURCE records
  uint64_t kept_bytes = 0;     // length of the journal after replay (damage cut off)
  std::optional<JournalDamage> damage;  // what was cut off, if anything
};

// Applies one record: ADD -> Restore under its id (skipped when the id is already present), REMOVE
// -> Remove (an absent id is a no-op), REMOVE_SOURCE -> RemoveSource. Returns how many references it
// added or removed (0 for a skipped ADD or a no-op removal).
size_t ApplyJournalRecord(const JournalRecord& record, ReferenceDatabase& database);

// Replays the journal at `path` over `database` (fresh, or just loaded from the snapshot the journal
// continues). Refuses (vpr::Error naming both sides, nothing applied or cut) a journal of another
// vocabulary id or shape, and one whose base next id is above database.next_id() (it continues a
// snapshot that is not this one). A base below database.next_id() means a checkpoint wrote this
// database's snapshot and crashed before replacing the journal: every record is already in it, so
// nothing is applied and `stale` is set. Otherwise every good record is applied in order and a
// damaged tail is cut off the file (TruncateFile) and described in `damage`.
JournalReplay ReplayJournal(const std::string& path, ReferenceDatabase& database);

}  // namespace vpr
