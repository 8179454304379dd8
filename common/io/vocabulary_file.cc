#include "io/vocabulary_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "io/byte_io.h"
#include "io/input_file.h"
#include "util/check.h"

namespace vpr {

namespace {
constexpr char kMagic[8] = {'V', 'P', 'R', 'V', 'O', 'C', 'A', 'B'};
constexpr uint32_t kVersion = 1;
constexpr size_t kMaxName = 4096;
constexpr uint32_t kMaxDim = 1u << 16;  // V and K bounds: rejects absurd headers before allocating

std::string HexId(uint32_t crc) {
  char buf[9];
  std::snprintf(buf, sizeof buf, "%08x", crc);
  return buf;
}
}  // namespace

std::vector<uint8_t> SerializeVocabulary(const Vocabulary& v) {
  ByteWriter w;
  w.Bytes(kMagic, sizeof kMagic);
  w.U32(kVersion);
  w.U32(static_cast<uint32_t>(v.V()));
  w.U32(static_cast<uint32_t>(v.K()));
  w.I32(v.info().top_n);
  w.F32(v.info().step);
  w.String(v.info().model_id);
  w.String(v.info().blob);
  w.Floats(v.centroids().data(), v.centroids().size());
  const uint32_t crc = Crc32(w.bytes().data(), w.bytes().size());
  w.U32(crc);
  return std::move(w.bytes());
}

namespace {

// What precedes the centroids: magic, version, V, K, N, q, model id, blob.
struct Header {
  uint32_t V = 0, K = 0;
  VocabularyInfo info;
  size_t length = 0;  // bytes of the header
  uint64_t FileSize() const { return length + static_cast<uint64_t>(V) * K * 4 + 4; }
};

constexpr size_t kMaxHeaderBytes = sizeof kMagic + 4 * 5 + (4 + kMaxName) * 2;

// Parses the header from the first bytes of a file (all of them, or at least kMaxHeaderBytes).
Header ParseHeader(const uint8_t* bytes, size_t size, const std::string& what) {
  VPR_CHECK(size > 0, what, ": empty file (0 bytes), not a vocabulary");
  VPR_CHECK(std::memcmp(bytes, kMagic, std::min(size, sizeof kMagic)) == 0, what,
            ": not a vpr vocabulary file (bad magic)");
  VPR_CHECK(size >= sizeof kMagic + 4, what, ": truncated (", size,
            " bytes; the magic and version alone take 12): an interrupted copy?");
  ByteReader r(bytes + sizeof kMagic, size - sizeof kMagic, what + ": truncated header");
  const uint32_t version = r.U32();
  VPR_CHECK(version == kVersion, what, ": vocabulary format version ", version, " is not supported (this build reads ",
            kVersion, ")");
  Header h;
  h.V = r.U32();
  h.K = r.U32();
  VPR_CHECK(h.V > 0 && h.V <= kMaxDim && h.K > 0 && h.K <= kMaxDim, what, ": implausible header V=", h.V, " K=", h.K,
            " (corrupt file?)");
  h.info.top_n = r.I32();
  h.info.step = r.F32();
  h.info.model_id = r.String(kMaxName);
  h.info.blob = r.String(kMaxName);
  h.length = size - r.remaining();
  return h;
}

// The header's V and K fix the file size: checked before the centroids are read.
void CheckFileSize(const Header& h, uint64_t size, const std::string& what) {
  const uint64_t expected = h.FileSize();
  VPR_CHECK(size >= expected, what, ": truncated: ", size, " bytes, but V=", h.V, " K=", h.K, " need ", expected,
            " (expected ", expected - h.length, " bytes of centroids and checksum, found ", size - h.length, ")");
  VPR_CHECK(size == expected, what, ": ", size - expected, " bytes after the checksum (expected ",
            expected - h.length, " bytes of centroids and checksum for V=", h.V, " K=", h.K, ", found ",
            size - h.length, "): a corrupt header, or not a vocabulary file");
}

}  // namespace

Vocabulary DeserializeVocabulary(const std::vector<uint8_t>& bytes, const std::string& what) {
  Header h = ParseHeader(bytes.data(), bytes.size(), what);
  CheckFileSize(h, bytes.size(), what);
  const uint32_t stored_crc = ByteReader(bytes.data() + bytes.size() - 4, 4, what).U32();
  const uint32_t crc = Crc32(bytes.data(), bytes.size() - 4);
  VPR_CHECK(crc == stored_crc, what, ": checksum mismatch (stored ", HexId(stored_crc), ", computed ", HexId(crc),
            "); the file is corrupt");
  VPR_CHECK(h.info.top_n > 0 && std::isfinite(h.info.step) && h.info.step > 0, what, ": invalid N=", h.info.top_n,
            " or q=", h.info.step);
  std::vector<float> centroids(static_cast<size_t>(h.V) * h.K);
  ByteReader r(bytes.data() + h.length, bytes.size() - h.length - 4, what);
  r.Floats(centroids.data(), centroids.size());
  for (size_t i = 0; i < centroids.size(); ++i) {
    VPR_CHECK(std::isfinite(centroids[i]), what, ": centroid of word ", i / h.K, " holds a non-finite value (",
              centroids[i], " at dimension ", i % h.K, "); the file was written from a broken training run");
  }
  Vocabulary vocabulary(std::move(h.info), static_cast<int>(h.V), static_cast<int>(h.K), std::move(centroids));
  vocabulary.set_id(HexId(crc));
  return vocabulary;
}

void WriteVocabulary(const std::string& path, Vocabulary& vocabulary) {
  const std::vector<uint8_t> bytes = SerializeVocabulary(vocabulary);
  WriteFileAtomically(path, bytes);
  vocabulary.set_id(DeserializeVocabulary(bytes, path).id());
}

Vocabulary ReadVocabulary(const std::string& path) {
  const InputFile file(path, "vocabulary '" + path + "'");
  // Magic, version and shape first: the size they imply is checked before the file is read whole.
  const std::vector<uint8_t> head = file.ReadPrefix(kMaxHeaderBytes);
  CheckFileSize(ParseHeader(head.data(), head.size(), file.what()), file.size(), file.what());
  return DeserializeVocabulary(file.ReadAll(), file.what());
}

}  // namespace vpr
