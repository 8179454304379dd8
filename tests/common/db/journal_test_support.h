// Helpers shared by the journal and durable database tests: a little-endian byte builder
// independent of io/byte_io, hand-built journal bytes, and an exact comparison of stored references.
#pragma once

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "db/journal_format.h"
#include "db/reference_database.h"
#include "db/seeded_reference.h"

namespace vpr::testing {

// Little-endian bytes built by hand, with zlib's crc32 (not vpr::Crc32).
struct HandBytes {
  std::vector<uint8_t> b;
  void U8(uint8_t v) { b.push_back(v); }
  void U32(uint32_t v) {
    for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  void U64(uint64_t v) {
    for (int i = 0; i < 8; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  void F32(float f) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    U32(u);
  }
  void Str(const std::string& s) {
    U32(static_cast<uint32_t>(s.size()));
    b.insert(b.end(), s.begin(), s.end());
  }
  void Append(const std::vector<uint8_t>& more) { b.insert(b.end(), more.begin(), more.end()); }
};

inline uint32_t ZlibCrc(const uint8_t* p, size_t n) { return static_cast<uint32_t>(crc32(0, p, static_cast<uInt>(n))); }

// Journal header as docs/formats.md lays it out (format version 2 unless told).
inline std::vector<uint8_t> HandHeader(const std::string& vocabulary, uint32_t V, uint32_t K, uint64_t base,
                                       uint32_t version = 2) {
  HandBytes h;
  for (char c : std::string("VPRJOURN")) h.U8(static_cast<uint8_t>(c));
  h.U32(version);
  h.Str(vocabulary);
  h.U32(V);
  h.U32(K);
  h.U64(base);
  h.U32(ZlibCrc(h.b.data(), h.b.size()));
  return h.b;
}

// A framed record: crc (of length, type, payload), length, type, payload.
inline std::vector<uint8_t> HandRecord(uint8_t type, const std::vector<uint8_t>& payload) {
  HandBytes tail;
  tail.U32(static_cast<uint32_t>(payload.size()));
  tail.U8(type);
  tail.Append(payload);
  HandBytes r;
  r.U32(ZlibCrc(tail.b.data(), tail.b.size()));
  r.Append(tail.b);
  return r.b;
}

// An ADD payload in reference record layout 2 (journal version 2), or 1 (version 1: no frame_id,
// key or regions).
inline std::vector<uint8_t> HandAddPayload(const ReferenceInfo& info, const VladDescriptor& d, int layout = 2) {
  HandBytes p;
  p.U64(info.id);
  p.Str(info.source);
  p.U64(static_cast<uint64_t>(info.frame));
  p.U64(static_cast<uint64_t>(info.stamp_ns));
  if (layout >= 2) {
    p.Str(info.frame_id);
    p.Str(info.key);
  }
  p.Str(info.metadata);
  if (layout >= 2) {
    p.U32(static_cast<uint32_t>(info.regions.count));
    p.U32(static_cast<uint32_t>(info.regions.code_bytes));
    for (uint8_t v : info.regions.boxes) p.U8(v);
    for (uint8_t v : info.regions.codes) p.U8(v);
  }
  p.U32(static_cast<uint32_t>(d.words.size()));
  for (WordId u : d.words) p.U32(static_cast<uint32_t>(u));
  for (float v : d.values) p.F32(v);
  return p.b;
}

inline std::vector<uint8_t> FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

inline void WriteBytes(const std::string& path, const std::vector<uint8_t>& bytes, size_t n) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(n));
}

// Every field of the stored reference `id` equals `info` (but its id) and `d`, bit for bit.
inline ::testing::AssertionResult SameReference(const ReferenceDatabase& db, ReferenceId id,
                                                const ReferenceInfo& info, const VladDescriptor& d) {
  ReferenceInfo got;
  VladDescriptor got_d;
  if (!db.GetInfo(id, &got) || !db.GetDescriptor(id, &got_d))
    return ::testing::AssertionFailure() << "reference " << id << " is missing";
  const std::string key = info.key.empty() ? info.source + "\n" + std::to_string(info.frame) : info.key;
  if (got.id != id || got.source != info.source || got.frame != info.frame || got.stamp_ns != info.stamp_ns ||
      got.metadata != info.metadata || got.frame_id != info.frame_id || got.key != key ||
      !(got.regions == info.regions))
    return ::testing::AssertionFailure() << "reference " << id << ": info differs (source '" << got.source
                                         << "', frame " << got.frame << ")";
  if (got_d.V != d.V || got_d.K != d.K || got_d.words != d.words || got_d.values.size() != d.values.size() ||
      std::memcmp(got_d.values.data(), d.values.data(), d.values.size() * sizeof(float)) != 0)
    return ::testing::AssertionFailure() << "reference " << id << ": descriptor bytes differ";
  return ::testing::AssertionSuccess();
}

// The journals the reader and replay tests build: V=16, K=8, seeded references under their own ids.
constexpr int kJournalV = 16, kJournalK = 8;
constexpr const char* kJournalVocabulary = "vocab-j1";

inline ReferenceInfo JournalInfo(ReferenceId id) {
  ReferenceInfo info = SeededInfo(id);
  info.id = id;
  return info;
}
inline VladDescriptor JournalDescriptor(ReferenceId id) { return SeededDescriptor(id, kJournalV, kJournalK, 1 + id % 4); }

// A journal of ADDs 1..n (header base 1); `ends` receives the header's end and each record's end.
inline std::vector<uint8_t> JournalOfAdds(int n, std::vector<size_t>* ends) {
  HandBytes j;
  j.Append(HandHeader(kJournalVocabulary, kJournalV, kJournalK, 1));
  ends->assign(1, j.b.size());
  for (ReferenceId id = 1; id <= static_cast<ReferenceId>(n); ++id) {
    j.Append(EncodeJournalAdd(JournalInfo(id), JournalDescriptor(id)));
    ends->push_back(j.b.size());
  }
  return j.b;
}

// The references of JournalOfAddsV1 as a version 1 journal holds them: no frame_id, the default key,
// no regions.
inline ReferenceInfo JournalInfoV1(ReferenceId id) {
  ReferenceInfo info = JournalInfo(id);
  info.frame_id.clear();
  info.key.clear();
  info.regions = RegionSignature{};
  return info;
}

// The same journal in format version 1 (header version 1, ADDs in reference record layout 1).
inline std::vector<uint8_t> JournalOfAddsV1(int n, std::vector<size_t>* ends) {
  HandBytes j;
  j.Append(HandHeader(kJournalVocabulary, kJournalV, kJournalK, 1, 1));
  ends->assign(1, j.b.size());
  for (ReferenceId id = 1; id <= static_cast<ReferenceId>(n); ++id) {
    j.Append(HandRecord(1, HandAddPayload(JournalInfoV1(id), JournalDescriptor(id), 1)));
    ends->push_back(j.b.size());
  }
  return j.b;
}

}  // namespace vpr::testing
