#include "shard_identity.h"

#include "io/byte_io.h"
#include "util/check.h"

namespace vpr::matcher {

uint32_t OwnerShard(const std::string& source, int64_t frame, uint32_t shard_count) {
  if (shard_count <= 1) return 0;
  const std::string key = source + '\n' + std::to_string(frame);
  return Crc32(key.data(), key.size()) % shard_count;
}

std::string ShardIdentity::Describe() const {
  return "shard " + std::to_string(index) + " of " + std::to_string(count);
}

void ShardIdentity::Check() const {
  VPR_CHECK(count >= 1 && count <= kMaxShards, "--shards must be in [1, ", kMaxShards, "], got ", count);
  VPR_CHECK(index < count, "--shard-index must be in [0, --shards) = [0, ", count, "), got ", index);
}

}  // namespace vpr::matcher
