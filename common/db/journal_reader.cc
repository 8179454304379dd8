#include "db/journal_reader.h"

#include <algorithm>
#include <cstdio>

#include "util/check.h"

namespace vpr {

namespace {

// Bytes fetched at once (more when one record is larger).
constexpr size_t kWindowBytes = size_t{1} << 20;
// Smallest payload of each type: ADD (id, empty source, frame, stamp, empty metadata, no words;
// from version 2 also an empty frame_id and key and no regions), REMOVE (an id), REMOVE_SOURCE
// (an empty source).
constexpr uint32_t kMinAddPayloadV1 = 8 + 4 + 8 + 8 + 4 + 4;
constexpr uint32_t kMinAddPayloadV2 = kMinAddPayloadV1 + 4 + 4 + 4 + 4;

uint32_t MinAddPayload(uint32_t version) { return version >= 2 ? kMinAddPayloadV2 : kMinAddPayloadV1; }

std::string Hex(uint32_t v) {
  char s[16];
  std::snprintf(s, sizeof s, "0x%08x", v);
  return s;
}

uint32_t U32At(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 | static_cast<uint32_t>(p[2]) << 16 |
         static_cast<uint32_t>(p[3]) << 24;
}

// Whether a frame could start a record a writer produced (length within the type's bounds).
bool PlausibleFrame(uint8_t type, uint32_t length, uint32_t version, uint64_t max_payload) {
  switch (static_cast<JournalRecordType>(type)) {
    case JournalRecordType::kAdd:
      return length >= MinAddPayload(version) && length <= max_payload;
    case JournalRecordType::kRemove:
      return length == 8;
    case JournalRecordType::kRemoveSource:
      return length >= 4 && length <= 4 + kMaxSourceLength;
  }
  return false;
}

}  // namespace

std::string JournalDamage::Describe(const std::string& path) const {
  const std::string where = "journal '" + path + "': ";
  const std::string span = std::to_string(bytes()) + " bytes from byte " + std::to_string(offset);
  switch (kind) {
    case Kind::kTornTail:
      return where + "torn tail at byte " + std::to_string(offset) + ": " + reason + "; dropping " +
             std::to_string(bytes()) + " bytes (an append cut short by a crash: it was never acknowledged)";
    case Kind::kDamagedTail:
      return where + "damaged last record at byte " + std::to_string(offset) + ": " + reason + " (" + span +
             " to the end of the file; not a cut-short append, so possibly an acknowledged change)";
    case Kind::kMiddle:
      return where + "damaged record at byte " + std::to_string(offset) + ": " + reason + "; " + span +
             " hold no valid record, the next valid record starts at byte " + std::to_string(end) +
             (one_record ? " (its own length leads there: one record lost)" : "");
  }
  return where + reason;
}

JournalReader::JournalReader(const std::string& path)
    : path_(path), file_(std::make_unique<InputFile>(path, "journal '" + path + "'")) {
  const std::vector<uint8_t> head = file_->ReadPrefix(MaxJournalHeaderBytes());
  header_length_ = DecodeJournalHeader(head.data(), head.size(), file_->what(), &header_);
  max_payload_ = MaxJournalPayloadBytes(header_.V, header_.K);
  offset_ = good_length_ = header_length_;
}

const uint8_t* JournalReader::Bytes(uint64_t offset, size_t n) {
  if (offset < window_offset_ || offset + n > window_offset_ + window_.size()) {
    const uint64_t want = std::min<uint64_t>(std::max(n, kWindowBytes), file_->size() - offset);
    window_.resize(static_cast<size_t>(want));
    file_->ReadAt(offset, window_.data(), window_.size());
    window_offset_ = offset;
  }
  return window_.data() + (offset - window_offset_);
}

JournalReader::Probe JournalReader::ProbeAt(uint64_t offset, JournalRecord* record) {
  Probe p;
  const uint64_t left = file_->size() - offset;
  if (left < kJournalFrameBytes) {
    p.status = Status::kFrameCut;
    p.reason = "record header cut short (" + std::to_string(left) + " of " + std::to_string(kJournalFrameBytes) +
               " bytes)";
    return p;
  }
  const uint8_t* frame = Bytes(offset, kJournalFrameBytes);
  const uint32_t stored_crc = U32At(frame);
  p.length = U32At(frame + 4);
  const uint8_t type = frame[8];
  if (p.length > max_payload_) {
    p.status = Status::kTooLong;
    p.reason = "record length " + std::to_string(p.length) + " exceeds the largest possible record (" +
               std::to_string(max_payload_) + " bytes for V=" + std::to_string(header_.V) + " K=" +
               std::to_string(header_.K) + ")";
    return p;
  }
  const uint64_t present = left - kJournalFrameBytes;
  if (present < p.length) {
    p.status = Status::kPayloadCut;
    p.reason = "record payload cut short (" + std::to_string(present) + " of " + std::to_string(p.length) + " bytes)";
    return p;
  }
  const uint8_t* payload = Bytes(offset + kJournalFrameBytes, p.length);
  const uint32_t crc = JournalRecordCrc(static_cast<JournalRecordType>(type), payload, p.length);
  if (crc != stored_crc) {
    p.status = Status::kBadCrc;
    p.reason = "CRC mismatch (stored " + Hex(stored_crc) + ", computed " + Hex(crc) + ")";
    return p;
  }
  try {
    *record = DecodeJournalPayload(type, payload, p.length, header_.V, header_.K, header_.version);
  } catch (const Error& e) {
    p.status = Status::kUndecodable;
    p.reason = std::string("undecodable record with a valid checksum: ") + e.what();
  }
  return p;
}

bool JournalReader::ValidAt(uint64_t offset, JournalRecord* record) {
  if (file_->size() - offset < kJournalFrameBytes) return false;
  const uint8_t* frame = Bytes(offset, kJournalFrameBytes);
  const uint32_t length = U32At(frame + 4);
  if (!PlausibleFrame(frame[8], length, header_.version, max_payload_)) return false;
  if (file_->size() - offset - kJournalFrameBytes < length) return false;
  return ProbeAt(offset, record).status == Status::kOk;
}

JournalDamage JournalReader::Resynchronise(uint64_t offset, const Probe& probe) {
  JournalDamage d;
  d.offset = offset;
  d.reason = probe.reason;
  const uint64_t size = file_->size();
  JournalRecord scratch;
  // Only a payload byte damaged: the record's own length leads to the next one.
  if (probe.status == Status::kBadCrc || probe.status == Status::kUndecodable) {
    const uint64_t next = offset + kJournalFrameBytes + probe.length;
    if (next < size && ValidAt(next, &scratch)) {
      d.kind = JournalDamage::Kind::kMiddle;
      d.end = next;
      d.one_record = true;
      return d;
    }
  }
  for (uint64_t at = offset + 1; at + kJournalFrameBytes <= size; ++at) {
    if (ValidAt(at, &scratch)) {
      d.kind = JournalDamage::Kind::kMiddle;
      d.end = at;
      return d;
    }
  }
  d.end = size;
  d.one_record = probe.status == Status::kFrameCut || probe.status == Status::kPayloadCut ||
                 ((probe.status == Status::kBadCrc || probe.status == Status::kUndecodable) &&
                  offset + kJournalFrameBytes + probe.length == size);
  // Torn only when the bytes there are a cut-short record: fewer than a frame, or a payload shorter
  // than its length whose checksum does not match as a whole record either (a damaged length field
  // of a complete last record would).
  bool torn = probe.status == Status::kFrameCut;
  if (probe.status == Status::kPayloadCut) {
    const uint8_t* frame = Bytes(offset, kJournalFrameBytes);
    const uint32_t stored_crc = U32At(frame);
    const uint8_t type = frame[8];
    const auto present = static_cast<uint32_t>(size - offset - kJournalFrameBytes);
    const uint8_t* payload = Bytes(offset + kJournalFrameBytes, present);
    torn = JournalRecordCrc(static_cast<JournalRecordType>(type), payload, present) != stored_crc;
    if (!torn) {
      d.reason += ", but its checksum matches the bytes present as a whole record: its length field is damaged";
    }
  }
  if (!torn) {
    bool zeros = true;
    for (uint64_t at = offset; zeros && at < size; at += kWindowBytes) {
      const size_t n = static_cast<size_t>(std::min<uint64_t>(kWindowBytes, size - at));
      const uint8_t* chunk = Bytes(at, n);
      zeros = std::all_of(chunk, chunk + n, [](uint8_t b) { return b == 0; });
    }
    if (zeros) {
      d.reason += "; all " + std::to_string(size - offset) +
                  " bytes are zero (the file was extended but the data never written, as a crash during an append "
                  "can leave it on some filesystems)";
    } else if (probe.status == Status::kBadCrc && d.one_record) {
      d.reason += "; a complete record (its length ends exactly at the end of the file) whose bytes changed after "
                  "they were written, or whose data never fully reached the disk";
    }
  }
  d.kind = torn ? JournalDamage::Kind::kTornTail : JournalDamage::Kind::kDamagedTail;
  return d;
}

bool JournalReader::Next(JournalRecord* record, uint64_t* offset) {
  while (offset_ < file_->size()) {
    const Probe p = ProbeAt(offset_, record);
    if (p.status == Status::kOk) {
      if (offset) *offset = offset_;
      offset_ += kJournalFrameBytes + p.length;
      good_length_ = offset_;
      ++records_;
      return true;
    }
    damages_.push_back(Resynchronise(offset_, p));
    offset_ = damages_.back().end;
  }
  return false;
}

}  // namespace vpr
