// The shard a database file belongs to. The snapshot format (common/db/database_file.h, version 1)
// has no field for it, so a small text file beside the snapshot, `<database>.shard`, records it:
//
//   # vpr-matcher shard record of refs-1.vprdb
//   shard_index 1
//   shard_count 3
//
// A sharded matcher writes it at start-up (before any snapshot of its own can exist) and refuses a
// snapshot whose record names another shard, or that has no record (saved by an unsharded matcher).
// An unsharded matcher writes none, so its files are exactly as before sharding existed.
#pragma once

#include <optional>
#include <string>

#include "db/reference_database.h"
#include "shard_identity.h"

namespace vpr::matcher {

std::string ShardRecordPath(const std::string& database_path);

// nullopt when there is no record; throws vpr::Error naming the file when it is malformed.
std::optional<ShardIdentity> ReadShardRecord(const std::string& database_path);

// Atomically (temp file + rename); throws vpr::Error naming the file.
void WriteShardRecord(const std::string& database_path, const ShardIdentity& shard);

// Start-up check of a snapshot `loaded` from `database_path` for a matcher that is `shard`: throws
// vpr::Error (naming the file, both shard identities and what to do) when the record names another
// shard, when a sharded matcher finds no record, or when a reference in it is not this shard's by
// the partition rule (a record copied beside the wrong file).
void CheckSnapshotShard(const std::string& database_path, const ShardIdentity& shard,
                        const ReferenceDatabase& loaded);

}  // namespace vpr::matcher
