// The single path by which the matcher changes its reference database, and takes snapshots of it.
#pragma once

#include <mutex>
#include <string>

#include "db/reference_database.h"

namespace vpr::matcher {

// One change to the database. Only additions exist today; removals (by id, by source) will be more
// kinds here, so that they too pass through DatabaseWriter::Apply.
struct Mutation {
  enum class Kind { kAdd };
  Kind kind = Kind::kAdd;
  ReferenceInfo info;         // for kAdd: everything but the id, which the database assigns
  VladDescriptor descriptor;  // for kAdd
};

// Every mutation goes through Apply, one at a time, and Save takes the same lock. That makes this
// the one place a crash-safe journal will go: Apply appends the mutation record (length + CRC) and
// fsyncs before applying it (write-ahead); Save writes the snapshot then truncates the journal, and
// start-up replays the journal over the snapshot. Nothing else in the matcher calls Add.
// Thread-safety: Apply and Save may be called from any threads; concurrent searches on the database
// go on meanwhile (the database allows them alongside a writer).
class DatabaseWriter {
 public:
  // `snapshot_path` empty: Save refuses (the matcher runs without --database).
  DatabaseWriter(ReferenceDatabase& database, std::string snapshot_path);

  // The id of the new reference; throws vpr::Error (database unchanged) on an invalid descriptor.
  ReferenceId Apply(Mutation mutation);

  // Writes the snapshot atomically (WriteDatabase: temp file + rename); throws vpr::Error naming the
  // file on failure, leaving the previous snapshot in place.
  void Save();

  const std::string& snapshot_path() const { return snapshot_path_; }

 private:
  ReferenceDatabase& database_;
  const std::string snapshot_path_;
  std::mutex mutex_;  // one mutation or snapshot at a time
};

}  // namespace vpr::matcher
