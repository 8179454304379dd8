// Snapshot file of a reference database (format in docs/formats.md, "Reference database
// snapshot"): what a matcher writes to survive a restart and reads back at start-up.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "db/reference_database.h"
#include "io/atomic_file.h"

namespace vpr {

// Writes every reference and next_id as one point-in-time view (ReferenceDatabase::VisitAll), to
// `path`.tmp then renamed over `path`, so a crash never leaves half a snapshot. Concurrent searches
// go on meanwhile; adds and removals wait while the references are copied out.
void WriteDatabase(const std::string& path, const ReferenceDatabase& database);
// The first half of WriteDatabase: the point-in-time view streamed into `file` (page cache only, so
// cheap next to Commit, which waits for the disk). A checkpoint does this with changes held back and
// commits after letting them go on.
void StreamDatabase(const ReferenceDatabase& database, AtomicFileWriter& file);

// What a snapshot's header says, read (magic, version and size checked; not the checksum) without
// loading the references: lets a caller name a mismatch of vocabulary or shape precisely.
struct SnapshotHeader {
  std::string vocabulary_id;
  int V = 0, K = 0;
  ReferenceId next_id = 0;
  uint64_t count = 0;
};
SnapshotHeader ReadSnapshotHeader(const std::string& path);

// Reads a snapshot into a new database (CreateDatabase) searching with `threads` (0 = all cores),
// storing its rows in binary16 when `half_precision` (the file does not record how the database that
// wrote it stored them: docs/formats.md).
// Throws vpr::Error naming the file when it is missing, truncated, corrupt (checksum), of another
// format version, holds invalid descriptors, or was made with a vocabulary other than
// `expected_vocabulary_id` (both ids named; empty accepts any).
// Magic, version and the header's file size are checked before the file is read whole.
std::unique_ptr<ReferenceDatabase> ReadDatabase(const std::string& path, const std::string& expected_vocabulary_id,
                                                int threads, bool half_precision = false);
// The same from a snapshot's bytes in memory; `what` names them in errors.
std::unique_ptr<ReferenceDatabase> ParseDatabase(const std::vector<uint8_t>& bytes, const std::string& what,
                                                 const std::string& expected_vocabulary_id, int threads,
                                                 bool half_precision = false);

}  // namespace vpr
