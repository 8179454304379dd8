// What replaying a damaged journal does to the file, so that no evidence is destroyed: the bytes it
// cuts off are copied first (docs/formats.md, "Enrolment journal": reading, damage and salvage).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "db/journal_reader.h"

namespace vpr {

// Keeps the journal at `path` as it is under a new, unused name (`path`.damaged-<UTC time>[-N]):
// a hard link to the same bytes, or a synced copy where a link is not possible. Returns the name.
std::string KeepDamagedJournal(const std::string& path);

// Copies the bytes of `path` from `offset` to its end into a new file (`path`.cut-at-<offset>[-N],
// synced) and returns its name: what cutting a damaged tail would otherwise destroy.
std::string KeepCutBytes(const std::string& path, uint64_t offset);

// Replaces the journal at `path` (temp file, fsync, rename, fsync of the folder) by its header (the
// first `header_length` bytes) and every byte outside `damages` (file order, as JournalReader
// reported them): the intact records, back to back.
void RewriteJournalWithout(const std::string& path, uint64_t header_length, const std::vector<JournalDamage>& damages);

}  // namespace vpr
