// One reference as bytes, laid out the same in the snapshot and in the journal's ADD records
// (docs/formats.md): id u64, source string, frame i64, stamp_ns i64, metadata string, nwords u32,
// words (nwords i32), values (nwords * K f32).
#pragma once

#include <string>

#include "db/reference_database.h"
#include "io/byte_io.h"
#include "vlad/vlad_descriptor.h"

namespace vpr {

void WriteReferenceRecord(ByteWriter& w, const ReferenceInfo& info, const VladDescriptor& descriptor);

// Reads one record of a V x K database into `info` and `descriptor`. Throws vpr::Error starting
// with `context` (e.g. "snapshot 'f': ") when the record claims more than V words or does not fit
// in the bytes left, before allocating for it. The descriptor is not validated (the caller does,
// with its own message).
void ReadReferenceRecord(ByteReader& r, int V, int K, const std::string& context, ReferenceInfo* info,
                         VladDescriptor* descriptor);

}  // namespace vpr
