#include "db/journal_format.h"

#include <cstring>

#include "db/file_vocabulary.h"
#include "db/reference_record.h"
#include "io/byte_io.h"
#include "util/check.h"

namespace vpr {

namespace {

constexpr char kMagic[8] = {'V', 'P', 'R', 'J', 'O', 'U', 'R', 'N'};
constexpr size_t kMaxVocabularyId = 4096;
constexpr int kMaxShape = 1 << 16;

void PatchU32(std::vector<uint8_t>& bytes, size_t offset, uint32_t v) {
  for (int i = 0; i < 4; ++i) bytes[offset + i] = static_cast<uint8_t>(v >> (8 * i));
}

}  // namespace

JournalRecord JournalRecord::Add(const ReferenceInfo& info, const VladDescriptor& descriptor) {
  JournalRecord r;
  r.type = JournalRecordType::kAdd;
  r.info = info;
  r.descriptor = descriptor;
  return r;
}

JournalRecord JournalRecord::Remove(ReferenceId id) {
  JournalRecord r;
  r.type = JournalRecordType::kRemove;
  r.info.id = id;
  return r;
}

JournalRecord JournalRecord::RemoveSource(const std::string& source) {
  JournalRecord r;
  r.type = JournalRecordType::kRemoveSource;
  r.info.source = source;
  return r;
}

std::vector<uint8_t> EncodeJournalHeader(const JournalHeader& header) {
  ByteWriter w;
  w.Bytes(kMagic, sizeof kMagic);
  w.U32(kJournalVersion);
  w.String(header.vocabulary_id);
  w.U32(static_cast<uint32_t>(header.V));
  w.U32(static_cast<uint32_t>(header.K));
  w.U64(header.base_next_id);
  w.U32(Crc32(w.bytes().data(), w.bytes().size()));
  return std::move(w.bytes());
}

size_t MaxJournalHeaderBytes() { return sizeof kMagic + 4 + 4 + kMaxVocabularyId + 4 + 4 + 8 + 4; }

size_t DecodeJournalHeader(const uint8_t* bytes, size_t size, const std::string& what, JournalHeader* header) {
  VPR_CHECK(size > 0, what, ": empty file (not a journal; a journal always holds its header)");
  VPR_CHECK(std::memcmp(bytes, kMagic, std::min(size, sizeof kMagic)) == 0, what,
            ": not a vpr enrolment journal (bad magic)");
  ByteReader r(bytes, size, what + " (header)");
  uint8_t magic[sizeof kMagic];
  r.Bytes(magic, sizeof magic);
  const uint32_t version = r.U32();
  VPR_CHECK(version >= 1 && version <= kJournalVersion, what, ": journal format version ", version,
            " is not supported (this build reads versions 1 to ", kJournalVersion, ")");
  JournalHeader h;
  h.version = version;
  h.vocabulary_id = r.String(kMaxVocabularyId);
  const uint32_t V = r.U32(), K = r.U32();
  h.base_next_id = r.U64();
  const size_t length = size - r.remaining();
  const uint32_t stored = r.U32();
  VPR_CHECK(Crc32(bytes, length) == stored, what, ": header checksum mismatch; the journal is corrupt");
  VPR_CHECK(V >= 1 && K >= 1 && V <= kMaxShape && K <= kMaxShape, what, ": implausible shape V=", V, " K=", K,
            " (corrupt header?)");
  VPR_CHECK(h.base_next_id >= 1, what, ": base next id 0 (corrupt header?)");
  h.V = static_cast<int>(V);
  h.K = static_cast<int>(K);
  *header = std::move(h);
  return length + 4;
}

void CheckJournalVocabulary(const JournalHeader& header, const std::string& what, const std::string& vocabulary_id,
                            int V, int K) {
  CheckFileVocabulary(what, header.vocabulary_id, header.V, header.K, vocabulary_id, V, K);
}

uint64_t MaxJournalPayloadBytes(int V, int K) { return MaxReferenceRecordBytes(V, K); }

uint32_t JournalRecordCrc(JournalRecordType type, const uint8_t* payload, uint32_t length) {
  uint8_t head[5];
  for (int i = 0; i < 4; ++i) head[i] = static_cast<uint8_t>(length >> (8 * i));
  head[4] = static_cast<uint8_t>(type);
  return Crc32(payload, length, Crc32(head, sizeof head));
}

namespace {

// Starts a record: crc and length are patched by Seal once the payload is in.
ByteWriter BeginRecord(JournalRecordType type, size_t payload_hint) {
  ByteWriter w;
  w.bytes().reserve(kJournalFrameBytes + payload_hint);
  w.U32(0);
  w.U32(0);
  const auto t = static_cast<uint8_t>(type);
  w.Bytes(&t, 1);
  return w;
}

std::vector<uint8_t> Seal(ByteWriter& w, JournalRecordType type) {
  std::vector<uint8_t>& bytes = w.bytes();
  const auto length = static_cast<uint32_t>(bytes.size() - kJournalFrameBytes);
  PatchU32(bytes, 4, length);
  PatchU32(bytes, 0, JournalRecordCrc(type, bytes.data() + kJournalFrameBytes, length));
  return std::move(bytes);
}

}  // namespace

std::vector<uint8_t> EncodeJournalAdd(const ReferenceInfo& info, const VladDescriptor& d) {
  ByteWriter w = BeginRecord(JournalRecordType::kAdd, 64 + info.source.size() + info.frame_id.size() +
                                                          info.key.size() + info.metadata.size() +
                                                          info.regions.bytes() + 4 * d.words.size() +
                                                          4 * d.values.size());
  WriteReferenceRecord(w, info, d);  // laid out as in the snapshot
  return Seal(w, JournalRecordType::kAdd);
}

std::vector<uint8_t> EncodeJournalRemove(ReferenceId id) {
  ByteWriter w = BeginRecord(JournalRecordType::kRemove, 8);
  w.U64(id);
  return Seal(w, JournalRecordType::kRemove);
}

std::vector<uint8_t> EncodeJournalRemoveSource(const std::string& source) {
  ByteWriter w = BeginRecord(JournalRecordType::kRemoveSource, 4 + source.size());
  w.String(source);
  return Seal(w, JournalRecordType::kRemoveSource);
}

std::vector<uint8_t> EncodeJournalRecord(const JournalRecord& record) {
  switch (record.type) {
    case JournalRecordType::kAdd:
      return EncodeJournalAdd(record.info, record.descriptor);
    case JournalRecordType::kRemove:
      return EncodeJournalRemove(record.info.id);
    case JournalRecordType::kRemoveSource:
      return EncodeJournalRemoveSource(record.info.source);
  }
  Fail("journal: cannot encode a record of unknown type ", static_cast<int>(record.type));
}

JournalRecord DecodeJournalPayload(uint8_t type, const uint8_t* payload, size_t length, int V, int K,
                                   uint32_t version) {
  ByteReader r(payload, length, "record payload");
  JournalRecord record;
  switch (static_cast<JournalRecordType>(type)) {
    case JournalRecordType::kAdd: {
      record.type = JournalRecordType::kAdd;
      const ReferenceInfo& info = record.info;
      VladDescriptor& d = record.descriptor;
      ReadReferenceRecord(r, version, V, K, "ADD: ", &record.info, &d);
      VPR_CHECK(info.id != 0 && info.id != UINT64_MAX, "ADD with invalid reference id ", info.id);
      try {
        d.Validate();
      } catch (const Error& e) {
        Fail("ADD of reference ", info.id, ": invalid descriptor: ", e.what());
      }
      try {
        info.regions.Validate();
      } catch (const Error& e) {
        Fail("ADD of reference ", info.id, ": invalid ", e.what());
      }
      break;
    }
    case JournalRecordType::kRemove:
      record.type = JournalRecordType::kRemove;
      record.info.id = r.U64();
      break;
    case JournalRecordType::kRemoveSource:
      record.type = JournalRecordType::kRemoveSource;
      record.info.source = r.String(kMaxSourceLength);
      break;
    default:
      Fail("unknown record type ", static_cast<int>(type));
  }
  VPR_CHECK(r.remaining() == 0, "record of type ", static_cast<int>(type), " has ", r.remaining(),
            " bytes after its payload");
  return record;
}

}  // namespace vpr
