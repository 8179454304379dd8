// One reference as bytes, laid out the same in the snapshot and in the journal's ADD records
// (docs/formats.md, "Reference record"). Layout 2 (current): id u64, source string, frame i64,
// stamp_ns i64, frame_id string, key string, metadata string, region count u32, code bytes u32,
// boxes (count x 4 u8), codes (count x code_bytes u8), nwords u32, words (nwords i32), values
// (nwords * K f32). Layout 1 (snapshot and journal version 1) ends the info at metadata and has no
// regions: such a record reads back with an empty frame_id and regions and the default key.
#pragma once

#include <cstdint>
#include <string>

#include "db/reference_database.h"
#include "io/byte_io.h"
#include "vlad/vlad_descriptor.h"

namespace vpr {

constexpr uint32_t kReferenceRecordLayout = 2;

// Writes the current layout.
void WriteReferenceRecord(ByteWriter& w, const ReferenceInfo& info, const VladDescriptor& descriptor);

// Reads one record of layout `layout` (1 or 2) of a V x K database into `info` and `descriptor`.
// Throws vpr::Error starting with `context` (e.g. "snapshot 'f': ") when the record claims more than
// V words or more regions than allowed, or does not fit in the bytes left, before allocating for it.
// Neither the descriptor nor the regions are validated (the caller does, with its own message).
void ReadReferenceRecord(ByteReader& r, uint32_t layout, int V, int K, const std::string& context,
                         ReferenceInfo* info, VladDescriptor* descriptor);

// Bytes of the longest record of the current layout in a V x K database (every limit reached).
uint64_t MaxReferenceRecordBytes(int V, int K);

}  // namespace vpr
