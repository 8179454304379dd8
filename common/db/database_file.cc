#include "db/database_file.h"

#include <algorithm>
#include <cstring>

#include "db/reference_record.h"
#include "io/byte_io.h"
#include "io/input_file.h"
#include "util/check.h"

namespace vpr {

namespace {

constexpr char kMagic[8] = {'V', 'P', 'R', 'R', 'E', 'F', 'D', 'B'};
// Version 2: records in reference record layout 2 (frame_id, key, regions); version 1 is still read.
constexpr uint32_t kVersion = 2;
constexpr size_t kMaxVocabularyId = 4096;
// magic, version, file size: readable before the checksum is, so a wrong file or version is named
// as such instead of as corruption.
constexpr size_t kPreambleBytes = sizeof kMagic + 4 + 8;
// Smallest record: id, source length, frame, stamp, metadata length, word count (layout 1); layout
// 2 adds the frame_id and key lengths and the region count and code size.
constexpr size_t kMinRecordBytesV1 = 8 + 4 + 8 + 8 + 4 + 4;
constexpr size_t kMinRecordBytesV2 = kMinRecordBytesV1 + 4 + 4 + 4 + 4;

}  // namespace

void WriteDatabase(const std::string& path, const ReferenceDatabase& database) {
  AtomicFileWriter file(path);
  StreamDatabase(database, file);
  file.Commit();
}

void StreamDatabase(const ReferenceDatabase& database, AtomicFileWriter& file) {
  // The header's size, next id and count are known only at the end: written as zeros, patched, and
  // the CRC of the whole file combined from the header's and the records' (streamed) CRCs.
  auto header = [&](uint64_t file_size, ReferenceId next_id, uint64_t count) {
    ByteWriter w;
    w.Bytes(kMagic, sizeof kMagic);
    w.U32(kVersion);
    w.U64(file_size);
    w.String(database.vocabulary_id());
    w.U32(static_cast<uint32_t>(database.V()));
    w.U32(static_cast<uint32_t>(database.K()));
    w.U64(next_id);
    w.U64(count);
    return std::move(w.bytes());
  };
  const std::vector<uint8_t> placeholder = header(0, 0, 0);
  file.Write(placeholder.data(), placeholder.size());
  constexpr size_t kFlushBytes = size_t{4} << 20;  // one buffer, reused: no fresh memory per record
  ByteWriter records;
  records.bytes().reserve(2 * kFlushBytes);
  uint32_t records_crc = 0;
  uint64_t records_bytes = 0, count = 0;
  auto flush = [&] {
    std::vector<uint8_t>& b = records.bytes();
    records_crc = Crc32(b.data(), b.size(), records_crc);
    records_bytes += b.size();
    file.Write(b.data(), b.size());
    b.clear();
  };
  const ReferenceId next_id = database.VisitAll([&](const ReferenceInfo& info, const VladDescriptor& d) {
    WriteReferenceRecord(records, info, d);
    ++count;
    if (records.bytes().size() >= kFlushBytes) flush();
  });
  flush();
  const uint64_t file_size = placeholder.size() + records_bytes + 4;
  const std::vector<uint8_t> final_header = header(file_size, next_id, count);
  file.WriteAt(0, final_header.data(), final_header.size());
  ByteWriter crc;
  crc.U32(Crc32Combine(Crc32(final_header.data(), final_header.size()), records_crc, records_bytes));
  file.Write(crc.bytes().data(), crc.bytes().size());
}

namespace {

// Magic, version and declared size, from the first bytes of a file of `file_size` bytes: another
// kind of file, another version, a truncated or overlong file are named as such, before the
// checksum is computed (and before a large file is read whole). Returns the format version.
uint32_t CheckPreamble(const uint8_t* bytes, size_t size, uint64_t file_size, const std::string& what) {
  VPR_CHECK(file_size > 0, what, ": empty file");
  VPR_CHECK(std::memcmp(bytes, kMagic, std::min(size, sizeof kMagic)) == 0, what,
            ": not a vpr reference database snapshot (bad magic)");
  VPR_CHECK(file_size >= kPreambleBytes && size >= kPreambleBytes, what, ": truncated (", file_size,
            " bytes, the header alone is ", kPreambleBytes, ")");
  ByteReader preamble(bytes + sizeof kMagic, kPreambleBytes - sizeof kMagic, what);
  const uint32_t version = preamble.U32();
  VPR_CHECK(version >= 1 && version <= kVersion, what, ": format version ", version,
            " is not supported (this build reads versions 1 to ", kVersion, ")");
  const uint64_t declared = preamble.U64();
  VPR_CHECK(file_size >= declared, what, ": truncated: ", file_size, " bytes of the ", declared,
            " its header declares (interrupted copy?)");
  VPR_CHECK(file_size == declared, what, ": ", file_size, " bytes but its header declares ", declared,
            " (trailing data or a corrupt header)");
  return version;
}

}  // namespace

SnapshotHeader ReadSnapshotHeader(const std::string& path) {
  const InputFile file(path, "reference database snapshot '" + path + "'");
  const std::vector<uint8_t> head = file.ReadPrefix(kPreambleBytes + 4 + kMaxVocabularyId + 4 + 4 + 8 + 8);
  CheckPreamble(head.data(), head.size(), file.size(), file.what());
  ByteReader r(head.data() + kPreambleBytes, head.size() - kPreambleBytes, file.what());
  SnapshotHeader h;
  h.vocabulary_id = r.String(kMaxVocabularyId);
  h.V = static_cast<int>(r.U32());
  h.K = static_cast<int>(r.U32());
  h.next_id = r.U64();
  h.count = r.U64();
  return h;
}

std::unique_ptr<ReferenceDatabase> ReadDatabase(const std::string& path, const std::string& expected_vocabulary_id,
                                                int threads, bool half_precision) {
  const InputFile file(path, "reference database snapshot '" + path + "'");
  const std::vector<uint8_t> preamble = file.ReadPrefix(kPreambleBytes);
  CheckPreamble(preamble.data(), preamble.size(), file.size(), file.what());
  return ParseDatabase(file.ReadAll(), file.what(), expected_vocabulary_id, threads, half_precision);
}

std::unique_ptr<ReferenceDatabase> ParseDatabase(const std::vector<uint8_t>& bytes, const std::string& what,
                                                 const std::string& expected_vocabulary_id, int threads,
                                                 bool half_precision) {
  const uint32_t version = CheckPreamble(bytes.data(), bytes.size(), bytes.size(), what);
  const uint64_t declared = bytes.size();
  VPR_CHECK(declared >= kPreambleBytes + 4, what, ": corrupt header (declares ", declared, " bytes)");
  const uint32_t stored_crc = ByteReader(bytes.data() + bytes.size() - 4, 4, what).U32();
  VPR_CHECK(Crc32(bytes.data(), bytes.size() - 4) == stored_crc, what, ": checksum mismatch; the file is corrupt");

  ByteReader r(bytes.data() + kPreambleBytes, bytes.size() - kPreambleBytes - 4, what);
  DatabaseOptions options;
  options.vocabulary_id = r.String(kMaxVocabularyId);
  VPR_CHECK(expected_vocabulary_id.empty() || options.vocabulary_id == expected_vocabulary_id, what,
            ": made with vocabulary '", options.vocabulary_id, "', but the vocabulary in use is '",
            expected_vocabulary_id, "'; rebuild the database with this vocabulary or load the matching one");
  options.V = static_cast<int>(r.U32());
  options.K = static_cast<int>(r.U32());
  options.threads = threads;
  options.half_precision = half_precision;
  VPR_CHECK(options.V > 0 && options.K > 0 && options.V <= (1 << 16) && options.K <= (1 << 16), what,
            ": implausible shape V=", options.V, " K=", options.K, " (corrupt file?)");
  const uint64_t next_id = r.U64();
  const uint64_t count = r.U64();
  VPR_CHECK(count <= r.remaining() / (version >= 2 ? kMinRecordBytesV2 : kMinRecordBytesV1), what, ": count ", count, " exceeds what ", r.remaining(),
            " bytes can hold (corrupt file?)");

  std::unique_ptr<ReferenceDatabase> database = CreateDatabase(options);
  for (uint64_t i = 0; i < count; ++i) {
    ReferenceInfo info;
    VladDescriptor d;
    ReadReferenceRecord(r, version, options.V, options.K, what + ": ", &info, &d);
    try {
      database->Restore(info, d);
    } catch (const Error& e) {
      Fail(what, ": record ", i, " (reference ", info.id, "): ", e.what());
    }
  }
  VPR_CHECK(r.remaining() == 0, what, ": ", r.remaining(), " unexpected bytes after the last reference");
  VPR_CHECK(next_id >= database->next_id(), what, ": next_id ", next_id, " is not above every stored id (",
            database->next_id() - 1, ") (corrupt file?)");
  database->RaiseNextId(next_id);
  return database;
}

}  // namespace vpr
