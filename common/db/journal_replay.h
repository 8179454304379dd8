// Replaying the enrolment journal over a database loaded from its snapshot (docs/formats.md,
// "Enrolment journal"), with the rules for damage: a proven torn tail is cut; a damaged tail is cut
// with a copy of its bytes kept; damage with intact records after it refuses the journal unless
// salvaging, which keeps every intact record and the damaged file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "db/journal_reader.h"
#include "db/reference_database.h"

namespace vpr {

struct JournalReplayOptions {
  // Damage with valid records after it: copy the journal aside and keep every intact record,
  // instead of refusing the journal.
  bool salvage = false;
};

// What replaying a journal did.
struct JournalReplay {
  JournalHeader header;
  bool stale = false;          // the snapshot already holds every record: nothing applied (see below)
  uint64_t records = 0;        // valid records read and applied
  uint64_t adds = 0;           // ADDs restored
  uint64_t skipped_adds = 0;   // ADDs whose id the database already held (counted and logged)
  std::vector<ReferenceId> skipped_ids;  // the first few of them, for the log
  uint64_t removals = 0;       // REMOVE records that removed a reference (absent ids are no-ops)
  uint64_t source_removals = 0;  // references removed by REMOVE_SOURCE records
  uint64_t kept_bytes = 0;     // length of the journal after replay (damage cut off or salvaged)
  std::vector<JournalDamage> damages;  // in file order
  uint64_t lost_bytes = 0;     // bytes of damage other than a torn tail (they may have held acknowledged changes)
  uint64_t lost_records = 0;   // at least this many records were in them (one per damaged stretch)
  bool lost_records_exact = true;  // every damaged stretch is exactly one record
  std::string damaged_copy;    // salvage: the damaged journal, kept under this name
  std::string cut_copy;        // a damaged tail cut off: its bytes, kept under this name
  std::vector<std::string> messages;  // one line each, for the log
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
// nothing is applied and `stale` is set. Otherwise every valid record is applied in order, and:
// - a torn tail (JournalDamage::kTornTail) is cut off the file;
// - a damaged tail is cut off after its bytes are copied (`cut_copy`);
// - damage in the middle throws vpr::Error naming the file, the byte offset, the reason and how many
//   valid records follow (the file untouched; `database` then holds the records before the damage
//   and is to be discarded), unless `options.salvage`: then the journal is kept as `damaged_copy`
//   and rewritten with every valid record, and the replay goes on over them.
// After any loss but a torn tail, database.next_id() is raised past every id the lost bytes could
// have held, so that no id a client was given is ever handed out again.
JournalReplay ReplayJournal(const std::string& path, ReferenceDatabase& database,
                            const JournalReplayOptions& options = {});

}  // namespace vpr
