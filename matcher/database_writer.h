// The single path by which the matcher changes its reference database, and takes snapshots of it.
#pragma once

#include <mutex>
#include <string>
#include <vector>

#include "db/durable_database.h"
#include "db/reference_database.h"

namespace vpr::matcher {

// One change to the database.
struct Mutation {
  enum class Kind { kAdd, kRemove, kRemoveSource };
  Kind kind = Kind::kAdd;
  ReferenceInfo info;         // kAdd: everything but the id, which the database assigns; kRemove: the
                              // id (the database's own); kRemoveSource: the source
  VladDescriptor descriptor;  // kAdd only
};

// What a mutation did.
struct Applied {
  ReferenceId id = 0;  // kAdd: the new reference's id
  size_t removed = 0;  // kRemove / kRemoveSource: references removed (0: no such id or source)
};

// Every mutation goes through Apply; nothing else in the matcher changes the database. Two modes:
// - durable (the matcher's --database FILE): a DurableDatabase (db/durable_database.h) with its
//   snapshot at FILE and journal at FILE.journal. Apply appends the mutation to the journal and
//   fdatasyncs it before applying and returning (write-ahead; concurrent Apply calls share writes and
//   syncs); Save is a checkpoint (new snapshot, then a fresh journal); start-up replays the journal.
// - plain: Apply changes `database` directly and Save writes it to `snapshot_path` (refused when
//   that is empty: the matcher runs without --database). Used by tests and memory-only matchers.
// Thread-safety: Apply and Save may be called from any threads; concurrent searches on the database
// go on meanwhile.
class DatabaseWriter {
 public:
  DatabaseWriter(ReferenceDatabase& database, std::string snapshot_path);
  explicit DatabaseWriter(DurableDatabase& durable);

  // For searches; change it only through Apply.
  const ReferenceDatabase& database() const { return durable_ ? durable_->database() : *database_; }

  // On disk on return in durable mode; throws vpr::Error (database unchanged) on an invalid
  // descriptor, and when the journal cannot be written.
  Applied Apply(Mutation mutation);
  // Several additions in order, with consecutive ids (returned); durable mode journals and syncs
  // them together (DurableDatabase::AddAll). All or nothing on an invalid entry.
  std::vector<ReferenceId> AddAll(const std::vector<ReferenceInfo>& infos,
                                  const std::vector<VladDescriptor>& descriptors);

  // Writes the snapshot atomically (temp file + fsync + rename; durable mode then starts an empty
  // journal); throws vpr::Error naming the file on failure, leaving the previous snapshot in place.
  void Save();

  const std::string& snapshot_path() const { return snapshot_path_; }
  // Bytes of the journal now (durable mode; 0 in plain mode).
  uint64_t journal_bytes() const { return durable_ ? durable_->journal_bytes() : 0; }

 private:
  ReferenceDatabase* database_ = nullptr;  // plain mode
  DurableDatabase* durable_ = nullptr;     // durable mode
  const std::string snapshot_path_;
  std::mutex mutex_;  // plain mode: one mutation or snapshot at a time (durable mode orders itself)
};

// Where the journal of snapshot FILE lives.
inline std::string JournalPathOf(const std::string& snapshot_path) { return snapshot_path + ".journal"; }

}  // namespace vpr::matcher
