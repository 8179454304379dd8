#include "db/journal_replay.h"

#include <algorithm>

#include "db/journal.h"
#include "db/journal_salvage.h"
#include "util/check.h"

namespace vpr {

namespace {

// Smallest framed ADD of any version: frame, id, empty source, frame, stamp, empty metadata, no words
// (version 1; version 2 adds 16 bytes): fewer ids per byte would undercount what lost bytes held.
constexpr uint64_t kMinAddRecordBytes = kJournalFrameBytes + 8 + 4 + 8 + 8 + 4 + 4;
// Concurrent appenders take their ids before their records are queued, so ids in a journal ascend in
// file order only up to the changes in flight at once: lost bytes may hide ids this far out of order.
constexpr uint64_t kOutOfOrderIds = 4096;
constexpr size_t kSkippedIdsLogged = 8;

bool IsMiddle(const JournalDamage& d) { return d.kind == JournalDamage::Kind::kMiddle; }

std::string Join(const std::vector<ReferenceId>& ids) {
  std::string s;
  for (ReferenceId id : ids) s += (s.empty() ? "" : ", ") + std::to_string(id);
  return s;
}

}  // namespace

size_t ApplyJournalRecord(const JournalRecord& record, ReferenceDatabase& database) {
  switch (record.type) {
    case JournalRecordType::kAdd: {
      ReferenceInfo present;
      if (database.GetInfo(record.info.id, &present)) return 0;
      database.Restore(record.info, record.descriptor);
      return 1;
    }
    case JournalRecordType::kRemove:
      return database.Remove(record.info.id) ? 1 : 0;
    case JournalRecordType::kRemoveSource:
      return database.RemoveSource(record.info.source);
  }
  Fail("journal: cannot apply a record of unknown type ", static_cast<int>(record.type));
}

JournalReplay ReplayJournal(const std::string& path, ReferenceDatabase& database, const JournalReplayOptions& options) {
  JournalReader reader(path);
  JournalReplay replay;
  replay.header = reader.header();
  const std::string what = "journal '" + path + "'";
  CheckJournalVocabulary(reader.header(), what, database.vocabulary_id(), database.V(), database.K());
  const ReferenceId base = reader.header().base_next_id, next = database.next_id();
  VPR_CHECK(base <= next, what, " continues a snapshot whose next id is ", base, ", but the snapshot loaded has ",
            next, " (", next == 1 ? "none" : "an older one",
            "): restore the snapshot it belongs to, or move the journal away to start without its changes");
  if (base < next) {
    replay.stale = true;
    replay.kept_bytes = reader.file_size();
    return replay;
  }

  // Records after damage in the middle are only counted unless salvaging: the journal is refused.
  uint64_t after_middle = 0;
  JournalRecord record;
  while (reader.Next(&record)) {
    const bool refusing = !options.salvage && std::any_of(reader.damages().begin(), reader.damages().end(), IsMiddle);
    if (refusing) {
      ++after_middle;
      continue;
    }
    ++replay.records;
    const size_t changed = ApplyJournalRecord(record, database);
    switch (record.type) {
      case JournalRecordType::kAdd:
        if (changed) {
          ++replay.adds;
        } else {
          ++replay.skipped_adds;
          if (replay.skipped_ids.size() < kSkippedIdsLogged) replay.skipped_ids.push_back(record.info.id);
        }
        break;
      case JournalRecordType::kRemove:
        replay.removals += changed;
        break;
      case JournalRecordType::kRemoveSource:
        replay.source_removals += changed;
        break;
    }
  }
  replay.damages = reader.damages();
  const auto first_middle = std::find_if(replay.damages.begin(), replay.damages.end(), IsMiddle);
  if (first_middle != replay.damages.end() && !options.salvage) {
    const size_t regions = replay.damages.size();
    Fail(first_middle->Describe(path), "; ", after_middle, " valid record", after_middle == 1 ? "" : "s",
         " follow it", regions > 1 ? " (" + std::to_string(regions) + " damaged stretches in all)" : "",
         ". Refusing to start: cutting the journal there would drop them. Nothing was changed; open it with salvage "
         "(vpr-matcher --salvage) to keep every intact record (the damaged journal is kept beside it), or restore "
         "the journal from a backup");
  }

  for (const JournalDamage& d : replay.damages) {
    replay.messages.push_back(d.Describe(path));
    if (d.torn()) continue;
    replay.lost_bytes += d.bytes();
    ++replay.lost_records;
    replay.lost_records_exact = replay.lost_records_exact && d.one_record;
  }
  if (first_middle != replay.damages.end()) {
    replay.damaged_copy = KeepDamagedJournal(path);
    RewriteJournalWithout(path, reader.header_length(), replay.damages);
    replay.kept_bytes = reader.file_size();
    for (const JournalDamage& d : replay.damages) replay.kept_bytes -= d.bytes();
    replay.messages.push_back(what + ": salvaged: kept " + std::to_string(replay.records) + " valid records, lost " +
                              (replay.lost_records_exact ? "" : "at least ") + std::to_string(replay.lost_records) +
                              " record" + (replay.lost_records == 1 ? "" : "s") + " (" +
                              std::to_string(replay.lost_bytes) + " bytes in " +
                              std::to_string(replay.damages.size()) + " damaged stretches); the damaged journal is "
                              "kept as '" + replay.damaged_copy + "'");
  } else if (!replay.damages.empty()) {
    const JournalDamage& tail = replay.damages.back();  // the only one: no damage in the middle
    if (!tail.torn()) {
      replay.cut_copy = KeepCutBytes(path, tail.offset);
      replay.messages.push_back(what + ": cut at byte " + std::to_string(tail.offset) + "; the " +
                                std::to_string(tail.bytes()) + " bytes cut off are kept in '" + replay.cut_copy + "'");
    }
    TruncateFile(path, tail.offset);
    replay.kept_bytes = tail.offset;
  } else {
    replay.kept_bytes = reader.file_size();
  }
  if (replay.lost_bytes > 0) {
    const ReferenceId raised = database.next_id() + replay.lost_bytes / kMinAddRecordBytes + 1 + kOutOfOrderIds;
    database.RaiseNextId(raised);
    replay.messages.push_back(what + ": ids continue from " + std::to_string(raised) +
                              ", past any id the lost bytes could have held (an id given out is never reused)");
  }
  if (replay.skipped_adds > 0) {
    replay.messages.push_back(what + ": " + std::to_string(replay.skipped_adds) + " ADD record" +
                              (replay.skipped_adds == 1 ? "" : "s") + " skipped, their ids already in the database (" +
                              Join(replay.skipped_ids) +
                              (replay.skipped_adds > replay.skipped_ids.size() ? ", ..." : "") +
                              "): the snapshot already holds them");
  }
  return replay;
}

}  // namespace vpr
