#include "io/vocabulary_file.h"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "io/byte_io.h"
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

Vocabulary DeserializeVocabulary(const std::vector<uint8_t>& bytes, const std::string& what) {
  VPR_CHECK(bytes.size() >= sizeof kMagic + 4 && std::memcmp(bytes.data(), kMagic, sizeof kMagic) == 0, what,
            ": not a vpr vocabulary file (bad magic)");
  ByteReader r(bytes.data(), bytes.size(), what);
  char magic[8];
  r.Bytes(magic, sizeof magic);
  const uint32_t version = r.U32();
  VPR_CHECK(version == kVersion, what, ": vocabulary format version ", version, " is not supported (this build reads ",
            kVersion, ")");
  VPR_CHECK(bytes.size() >= 4, what, ": truncated");
  const uint32_t stored_crc = ByteReader(bytes.data() + bytes.size() - 4, 4, what).U32();
  const uint32_t V = r.U32(), K = r.U32();
  VPR_CHECK(V > 0 && V <= kMaxDim && K > 0 && K <= kMaxDim, what, ": implausible header V=", V, " K=", K,
            " (corrupt file?)");
  VocabularyInfo info;
  info.top_n = r.I32();
  info.step = r.F32();
  info.model_id = r.String(kMaxName);
  info.blob = r.String(kMaxName);
  const size_t expected = static_cast<size_t>(V) * K * 4 + 4;
  VPR_CHECK(r.remaining() == expected, what, ": expected ", expected, " bytes of centroids and checksum for V=", V,
            " K=", K, ", found ", r.remaining(), " (truncated or corrupt file)");
  const uint32_t crc = Crc32(bytes.data(), bytes.size() - 4);
  VPR_CHECK(crc == stored_crc, what, ": checksum mismatch (stored ", HexId(stored_crc), ", computed ", HexId(crc),
            "); the file is corrupt");
  VPR_CHECK(info.top_n > 0 && std::isfinite(info.step) && info.step > 0, what, ": invalid N=", info.top_n,
            " or q=", info.step);
  std::vector<float> centroids(static_cast<size_t>(V) * K);
  r.Floats(centroids.data(), centroids.size());
  Vocabulary vocabulary(std::move(info), static_cast<int>(V), static_cast<int>(K), std::move(centroids));
  vocabulary.set_id(HexId(crc));
  return vocabulary;
}

void WriteVocabulary(const std::string& path, Vocabulary& vocabulary) {
  const std::vector<uint8_t> bytes = SerializeVocabulary(vocabulary);
  WriteFileAtomically(path, bytes);
  vocabulary.set_id(DeserializeVocabulary(bytes, path).id());
}

Vocabulary ReadVocabulary(const std::string& path) {
  return DeserializeVocabulary(ReadFileBytes(path), "vocabulary '" + path + "'");
}

}  // namespace vpr
