// One journal record's payload (common/db/journal_format.h, DecodeJournalPayload) for V=16, K=8:
// the first byte is the record type (its high bit set: a version 1 journal's record, layout 1), the
// rest the payload. Refused, or a record that encodes (in the current layout) back to exactly these
// bytes; a version 1 record encodes to one that decodes back to the same reference.
#include <algorithm>
#include <cstring>

#include "db/journal_format.h"
#include "fuzz_support.h"

VPR_FUZZ_TARGET {
  if (size == 0) return 0;
  const bool v1 = (data[0] & 0x80) != 0;
  const uint8_t type = data[0] & 0x7F;
  vpr::fuzz::Refusable([&] {
    const vpr::JournalRecord record = vpr::DecodeJournalPayload(type, data + 1, size - 1, 16, 8, v1 ? 1 : 2);
    const std::vector<uint8_t> framed = vpr::EncodeJournalRecord(record);
    if (framed[8] != type) __builtin_trap();
    if (!v1) {
      if (framed.size() != vpr::kJournalFrameBytes + size - 1 ||
          !std::equal(framed.begin() + vpr::kJournalFrameBytes, framed.end(), data + 1))
        __builtin_trap();
      return;
    }
    const vpr::JournalRecord again = vpr::DecodeJournalPayload(type, framed.data() + vpr::kJournalFrameBytes,
                                                               framed.size() - vpr::kJournalFrameBytes, 16, 8, 2);
    const vpr::ReferenceInfo &a = record.info, &b = again.info;
    if (a.id != b.id || a.source != b.source || a.frame != b.frame || a.stamp_ns != b.stamp_ns ||
        a.frame_id != b.frame_id || a.key != b.key || a.metadata != b.metadata || !(a.regions == b.regions) ||
        record.descriptor.words != again.descriptor.words ||
        record.descriptor.values.size() != again.descriptor.values.size() ||
        !std::equal(record.descriptor.values.begin(), record.descriptor.values.end(), again.descriptor.values.begin(),
                    [](float x, float y) { return std::memcmp(&x, &y, sizeof x) == 0; }))
      __builtin_trap();
  });
  return 0;
}
