// One journal record's payload (common/db/journal_format.h, DecodeJournalPayload) for V=16, K=8:
// the first byte is the record type, the rest the payload. Refused, or a record that encodes back to
// exactly these bytes.
#include "db/journal_format.h"
#include "fuzz_support.h"

VPR_FUZZ_TARGET {
  if (size == 0) return 0;
  vpr::fuzz::Refusable([&] {
    const vpr::JournalRecord record = vpr::DecodeJournalPayload(data[0], data + 1, size - 1, 16, 8);
    const std::vector<uint8_t> framed = vpr::EncodeJournalRecord(record);
    if (framed.size() != vpr::kJournalFrameBytes + size - 1 || framed[8] != data[0] ||
        !std::equal(framed.begin() + vpr::kJournalFrameBytes, framed.end(), data + 1))
      __builtin_trap();
  });
  return 0;
}
