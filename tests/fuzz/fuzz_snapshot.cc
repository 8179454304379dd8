// Reference database snapshots (common/db/database_file.h, versions 1 and 2): refused, or a database
// whose every reference reads back with a valid descriptor, region signature and key.
#include "db/database_file.h"
#include "fuzz_support.h"

namespace {
void Read(const std::vector<uint8_t>& bytes) {
  vpr::fuzz::Refusable([&] {
    const std::unique_ptr<vpr::ReferenceDatabase> db = vpr::ParseDatabase(bytes, "fuzz", "", 1);
    size_t visited = 0;
    db->VisitAll([&](const vpr::ReferenceInfo& info, const vpr::VladDescriptor& d) {
      if (info.id == 0 || info.id >= db->next_id()) __builtin_trap();
      d.Validate();
      info.regions.Validate();
      if (info.key.empty()) __builtin_trap();
      ++visited;
    });
    if (visited != db->size()) __builtin_trap();
  });
}
}  // namespace

VPR_FUZZ_TARGET {
  std::vector<uint8_t> bytes(data, data + size);
  Read(bytes);
  // Resealed: the header's file size (bytes 12..19) made true and the checksum recomputed.
  const uint64_t n = bytes.size();
  vpr::fuzz::PutU32(bytes, 12, static_cast<uint32_t>(n));
  vpr::fuzz::PutU32(bytes, 16, static_cast<uint32_t>(n >> 32));
  Read(vpr::fuzz::ResealTrailingCrc(bytes));
  return 0;
}
