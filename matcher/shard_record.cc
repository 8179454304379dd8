#include "shard_record.h"

#include <filesystem>
#include <sstream>

#include "io/byte_io.h"
#include "util/check.h"

namespace vpr::matcher {

std::string ShardRecordPath(const std::string& database_path) { return database_path + ".shard"; }

std::optional<ShardIdentity> ReadShardRecord(const std::string& database_path) {
  const std::string path = ShardRecordPath(database_path);
  if (!std::filesystem::exists(path)) return std::nullopt;
  const std::vector<uint8_t> bytes = ReadFileBytes(path, 1 << 16);  // two short lines
  std::istringstream in(std::string(bytes.begin(), bytes.end()));
  std::optional<long long> index, count;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string key;
    long long value = -1;
    fields >> key >> value;
    VPR_CHECK(fields && value >= 0, "shard record '", path, "': malformed line '", line,
              "' (expected 'shard_index N' and 'shard_count N')");
    if (key == "shard_index") index = value;
    else if (key == "shard_count") count = value;
    else Fail("shard record '", path, "': unknown key '", key, "'");
  }
  VPR_CHECK(index && count, "shard record '", path, "': needs both shard_index and shard_count");
  VPR_CHECK(*count >= 1 && *count <= kMaxShards && *index < *count, "shard record '", path, "': shard ", *index,
            " of ", *count, " is not a valid shard");
  return ShardIdentity{static_cast<uint32_t>(*index), static_cast<uint32_t>(*count)};
}

void WriteShardRecord(const std::string& database_path, const ShardIdentity& shard) {
  std::ostringstream out;
  out << "# vpr-matcher shard record of " << std::filesystem::path(database_path).filename().string()
      << ": the snapshot holds only this shard's references (docs/dds.md, Sharding)\n"
      << "shard_index " << shard.index << "\nshard_count " << shard.count << "\n";
  const std::string text = out.str();
  WriteFileAtomically(ShardRecordPath(database_path), std::vector<uint8_t>(text.begin(), text.end()));
}

void CheckSnapshotShard(const std::string& database_path, const ShardIdentity& shard,
                        const ReferenceDatabase& loaded) {
  const std::optional<ShardIdentity> saved = ReadShardRecord(database_path);
  const std::string what = "database '" + database_path + "'";
  if (saved) {
    VPR_CHECK(saved->index == shard.index && saved->count == shard.count, what, " was saved by ", saved->Describe(),
              " (", ShardRecordPath(database_path), ") but this matcher is ", shard.Describe(),
              "; give every shard its own --database, or start this one with --shards ", saved->count,
              " --shard-index ", saved->index);
  } else if (shard.sharded()) {
    Fail(what, " has no shard record (", ShardRecordPath(database_path), "): it was saved by an unsharded matcher, so ",
         "its references are not partitioned; this matcher is ", shard.Describe(),
         ". Serve it unsharded, or enrol the references again into the shards");
  }
  if (!shard.sharded()) return;
  std::string stray;
  loaded.VisitAll([&](const ReferenceInfo& info, const VladDescriptor&) {
    if (stray.empty() && !shard.Owns(info.source, info.frame))
      stray = "reference " + std::to_string(info.id) + " (source '" + info.source + "' frame " +
              std::to_string(info.frame) + ") belongs to shard " +
              std::to_string(OwnerShard(info.source, info.frame, shard.count));
  });
  VPR_CHECK(stray.empty(), what, " is recorded as ", shard.Describe(), " but its ", stray,
            "; the shard record does not belong to this file");
}

}  // namespace vpr::matcher
