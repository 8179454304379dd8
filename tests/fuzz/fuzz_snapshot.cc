// Reference database snapshots (common/db/database_file.h): refused, or a database whose every
// reference reads back.
#include "db/database_file.h"
#include "fuzz_support.h"

VPR_FUZZ_TARGET {
  vpr::fuzz::Refusable([&] {
    const std::unique_ptr<vpr::ReferenceDatabase> db =
        vpr::ParseDatabase(std::vector<uint8_t>(data, data + size), "fuzz", "", 1);
    size_t visited = 0;
    db->VisitAll([&](const vpr::ReferenceInfo& info, const vpr::VladDescriptor& d) {
      if (info.id == 0 || info.id >= db->next_id()) __builtin_trap();
      d.Validate();
      ++visited;
    });
    if (visited != db->size()) __builtin_trap();
  });
  return 0;
}
