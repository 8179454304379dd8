// Whole journal files (common/db/journal_reader.h): the header refused, or every record read and
// every damaged stretch described, resynchronising to the end; the valid records applied to a
// database of the journal's own shape.
#include <algorithm>

#include "db/journal_reader.h"
#include "db/journal_replay.h"
#include "fuzz_support.h"

namespace {

uint32_t U32At(const std::vector<uint8_t>& b, size_t at) {
  return static_cast<uint32_t>(b[at]) | static_cast<uint32_t>(b[at + 1]) << 8 | static_cast<uint32_t>(b[at + 2]) << 16 |
         static_cast<uint32_t>(b[at + 3]) << 24;
}

// The header's CRC and every record's CRC (walking the length fields) recomputed, so that mutations
// reach the decoding behind them (docs/formats.md: header crc after base next id; record crc over
// length, type and payload).
std::vector<uint8_t> Resealed(std::vector<uint8_t> b) {
  if (b.size() < 16) return b;
  const size_t header_crc = 8 + 4 + 4 + static_cast<size_t>(U32At(b, 12)) + 4 + 4 + 8;
  if (header_crc + 4 > b.size() || U32At(b, 12) > 4096) return b;
  vpr::fuzz::PutU32(b, header_crc, vpr::Crc32(b.data(), header_crc));
  for (size_t at = header_crc + 4; at + vpr::kJournalFrameBytes <= b.size();) {
    const uint32_t length = U32At(b, at + 4);
    if (length > b.size() - at - vpr::kJournalFrameBytes) break;
    vpr::fuzz::PutU32(b, at, vpr::Crc32(b.data() + at + 4, 5 + length));
    at += vpr::kJournalFrameBytes + length;
  }
  return b;
}

void Read(const uint8_t* data, size_t size) {
  vpr::fuzz::MemoryFile file(data, size);
  if (!file.ok()) return;
  vpr::fuzz::Refusable([&] {
    vpr::JournalReader reader(file.path());
    vpr::DatabaseOptions o;
    o.vocabulary_id = reader.header().vocabulary_id;
    o.V = std::min(reader.header().V, 256);  // a database of 2^16 x 2^16 would be the test's cost, not the reader's
    o.K = std::min(reader.header().K, 256);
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
}

}  // namespace

VPR_FUZZ_TARGET {
  Read(data, size);
  const std::vector<uint8_t> resealed = Resealed(std::vector<uint8_t>(data, data + size));
  Read(resealed.data(), resealed.size());
  return 0;
}
