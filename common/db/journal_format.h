// The enrolment journal's bytes (docs/formats.md, "Enrolment journal"): the file header and the
// framed records, encoded and decoded in one place so writer, reader and tests agree.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "db/reference_database.h"
#include "vlad/vlad_descriptor.h"

namespace vpr {

// Version 2: ADD records in reference record layout 2 (frame_id, key, regions). Version 1 journals
// are still read (layout 1); a database never appends to one (it is converted by a checkpoint at open).
constexpr uint32_t kJournalVersion = 2;
// crc u32, length u32, type u8: what precedes every payload.
constexpr size_t kJournalFrameBytes = 9;

// What a journal continues: the vocabulary its descriptors come from, and the snapshot it follows.
struct JournalHeader {
  std::string vocabulary_id;
  int V = 0;
  int K = 0;
  ReferenceId base_next_id = 1;  // next id of the snapshot this journal continues (1: none)
  uint32_t version = kJournalVersion;  // as read; always kJournalVersion when written
};

enum class JournalRecordType : uint8_t { kAdd = 1, kRemove = 2, kRemoveSource = 3 };

// One change. kAdd: `info` (id included) and `descriptor`; kRemove: `info.id`; kRemoveSource:
// `info.source`. Other fields are unused.
struct JournalRecord {
  JournalRecordType type = JournalRecordType::kAdd;
  ReferenceInfo info;
  VladDescriptor descriptor;

  static JournalRecord Add(const ReferenceInfo& info, const VladDescriptor& descriptor);
  static JournalRecord Remove(ReferenceId id);
  static JournalRecord RemoveSource(const std::string& source);
};

// Whole header, CRC included.
std::vector<uint8_t> EncodeJournalHeader(const JournalHeader& header);

// Parses a header from the start of `bytes` (which may hold more); returns its length. Throws
// vpr::Error naming `what` (the file) on a short, foreign, newer or corrupt header.
size_t DecodeJournalHeader(const uint8_t* bytes, size_t size, const std::string& what, JournalHeader* header);

// Longest header: what a reader fetches before it knows the vocabulary id's length.
size_t MaxJournalHeaderBytes();

// Throws vpr::Error naming both sides unless the journal holds descriptors of this vocabulary and shape.
void CheckJournalVocabulary(const JournalHeader& header, const std::string& what, const std::string& vocabulary_id,
                            int V, int K);

// Largest payload a valid record of a V x K journal can have (an ADD with every limit reached).
uint64_t MaxJournalPayloadBytes(int V, int K);

// Framing (crc, length, type) and payload of one record. The three direct forms spare the appender
// a copy of the descriptor.
std::vector<uint8_t> EncodeJournalRecord(const JournalRecord& record);
std::vector<uint8_t> EncodeJournalAdd(const ReferenceInfo& info, const VladDescriptor& descriptor);
std::vector<uint8_t> EncodeJournalRemove(ReferenceId id);
std::vector<uint8_t> EncodeJournalRemoveSource(const std::string& source);

// CRC-32 the frame stores for a record of `type` with this payload (covers length, type, payload).
uint32_t JournalRecordCrc(JournalRecordType type, const uint8_t* payload, uint32_t length);

// Decodes a payload whose CRC already matched, of a journal of format `version`. Throws vpr::Error
// with the reason (unknown type, wrong length, invalid descriptor, regions or id) when it is not a
// record a writer could have produced.
JournalRecord DecodeJournalPayload(uint8_t type, const uint8_t* payload, size_t length, int V, int K,
                                   uint32_t version = kJournalVersion);

}  // namespace vpr
