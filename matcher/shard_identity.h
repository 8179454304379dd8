// Which part of the references a matcher holds when several matchers share the load (docs/dds.md,
// "Sharding"). The rule depends on the descriptor alone, so every shard agrees on the owner of an
// enrolment without talking to the others; reference ids stay unique across shards.
#pragma once

#include <cstdint>
#include <string>

#include "db/reference_database.h"

namespace vpr::matcher {

// Most shards one matcher set may be split into (a sanity bound on --shards, not a design limit).
constexpr uint32_t kMaxShards = 1024;

// The shard that owns the reference (source, frame) among `shard_count`:
// CRC-32(source + '\n' + decimal frame) % shard_count (CRC-32 of zlib, vpr::Crc32).
uint32_t OwnerShard(const std::string& source, int64_t frame, uint32_t shard_count);

// Shard `index` of `count`; {0, 1} is an unsharded matcher, whose ids and behaviour are unchanged.
struct ShardIdentity {
  uint32_t index = 0;
  uint32_t count = 1;

  bool sharded() const { return count > 1; }
  bool Owns(const std::string& source, int64_t frame) const { return OwnerShard(source, frame, count) == index; }
  // The id clients see: local_id * count + index. Local ids are the database's own (from 1, never
  // reused, persisted), so global ids are unique across shards and stable across restarts.
  ReferenceId GlobalId(ReferenceId local_id) const { return local_id * count + index; }
  // Whether global id `id` names a reference of this shard, and its local id then.
  bool IsGlobalIdMine(ReferenceId id) const { return id % count == index && id / count > 0; }
  ReferenceId LocalId(ReferenceId global_id) const { return global_id / count; }
  // "shard 1 of 3"
  std::string Describe() const;
  // Throws vpr::Error naming --shards / --shard-index.
  void Check() const;
};

}  // namespace vpr::matcher
