// The single path by which the matcher changes its reference database, and takes snapshots of it.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "db/memory_store.h"
#include "db/reference_store.h"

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

// Every mutation goes through Apply; nothing else in the matcher changes the database. It goes to a
// ReferenceStore (db/reference_store.h), whichever kind the matcher runs with:
// - durable (the matcher's --database FILE): a DurableDatabase (db/durable_database.h) with its
//   snapshot at FILE and journal at FILE.journal. Apply appends the mutation to the journal and
//   fdatasyncs it before applying and returning (write-ahead; concurrent Apply calls share writes and
//   syncs); Save is a checkpoint (new snapshot, then a fresh journal); start-up replays the journal.
// - in memory (db/memory_store.h): Apply changes the database directly and Save writes it to the
//   store's snapshot path (refused when there is none: the matcher runs without --database).
// Thread-safety: Apply and Save may be called from any threads; concurrent searches on the database
// go on meanwhile.
class DatabaseWriter {
 public:
  // `store` must outlive the writer.
  explicit DatabaseWriter(ReferenceStore& store);
  // Over a MemoryStore of `database` (tests): Save writes `snapshot_path` (refused when empty).
  DatabaseWriter(ReferenceDatabase& database, std::string snapshot_path);

  // For searches; change it only through Apply.
  const ReferenceDatabase& database() const { return store_.database(); }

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

  std::string snapshot_path() const { return store_.snapshot_path(); }
  // Bytes of the journal now (0 for a store without one: in memory).
  uint64_t journal_bytes() const { return store_.journal_bytes(); }
  // Records in the journal now, since the last checkpoint (0 in memory).
  uint64_t journal_records() const { return store_.journal_records(); }

 private:
  std::unique_ptr<MemoryStore> owned_;  // the second constructor's store
  ReferenceStore& store_;
};

// Where the journal of snapshot FILE lives.
inline std::string JournalPathOf(const std::string& snapshot_path) { return snapshot_path + ".journal"; }
// The lock file that keeps a second matcher off snapshot FILE (db/database_lock.h).
inline std::string LockPathOf(const std::string& snapshot_path) { return snapshot_path + ".lock"; }

}  // namespace vpr::matcher
