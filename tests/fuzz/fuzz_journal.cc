// Whole journal files (common/db/journal_reader.h): the header refused, or every record read and
// every damaged stretch described, resynchronising to the end; the valid records applied to a
// database of the journal's own shape.
#include <algorithm>

#include "db/journal_reader.h"
#include "db/journal_replay.h"
#include "fuzz_support.h"

VPR_FUZZ_TARGET {
  vpr::fuzz::MemoryFile file(data, size);
  if (!file.ok()) return 0;
  vpr::fuzz::Refusable([&] {
    vpr::JournalReader reader(file.path());
    vpr::DatabaseOptions o;
    o.vocabulary_id = reader.header().vocabulary_id;
    o.V = std::min(reader.header().V, 4096);  // a database of 2^16 x 2^16 would be the test's, not the reader's, cost
    o.K = std::min(reader.header().K, 4096);
    o.threads = 1;
    std::unique_ptr<vpr::ReferenceDatabase> db = vpr::CreateDatabase(o);
    vpr::JournalRecord record;
    uint64_t offset = 0, last = 0;
    while (reader.Next(&record, &offset)) {
      if (offset < last || offset >= reader.file_size()) __builtin_trap();
      last = offset;
      if (record.type == vpr::JournalRecordType::kAdd && (record.descriptor.V != o.V || record.descriptor.K != o.K))
        continue;
      vpr::fuzz::Refusable([&] { vpr::ApplyJournalRecord(record, *db); });
    }
    uint64_t at = reader.header_length();
    for (const vpr::JournalDamage& d : reader.damages()) {
      if (d.offset < at || d.end <= d.offset || d.end > reader.file_size()) __builtin_trap();
      at = d.end;
      (void)d.Describe("fuzz");
    }
  });
  return 0;
}
