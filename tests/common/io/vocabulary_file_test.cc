// The vocabulary file (common/io/vocabulary_file.h): round trip, identity, and a hostile-input suite
// (missing file, bad magic, other version, every truncation, every flipped byte, absurd header).
#include "io/vocabulary_file.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <regex>

#include "io/byte_io.h"
#include "testing/test_support.h"

namespace vpr {
namespace {

using testing::TempDir;

// V = 3, K = 4 with awkward values: -0, a denormal, the largest float, a tiny negative.
Vocabulary Sample() {
  return Vocabulary({"squeezenet1.1_places365", "fire6/concat", 200, 0.75f}, 3, 4,
                    {-0.0f, 1e-42f, std::numeric_limits<float>::max(), -1e-30f, 1, 2, 3, 4, 0.1f, -0.2f, 0.3f, -0.4f});
}

// Header offsets (docs/formats.md): magic 0..7, version 8, V 12, K 16, N 20, q 24, model id string 28.
void PutU32(std::vector<uint8_t>& b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<uint8_t>(v >> (8 * i));
}
// Recomputes the trailing CRC so that a test reaches the check after it.
void Reseal(std::vector<uint8_t>& b) {
  PutU32(b, b.size() - 4, static_cast<uint32_t>(crc32(0, b.data(), static_cast<uInt>(b.size() - 4))));
}

TEST(VocabularyFile, RoundTripIsBitExact) {
  TempDir dir;
  const std::string path = dir.File("v.vocab");
  Vocabulary v = Sample();
  WriteVocabulary(path, v);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const Vocabulary r = ReadVocabulary(path);
  EXPECT_EQ(r.V(), 3);
  EXPECT_EQ(r.K(), 4);
  EXPECT_EQ(r.info(), v.info());
  EXPECT_EQ(r.info().model_id, "squeezenet1.1_places365");
  EXPECT_EQ(r.info().blob, "fire6/concat");
  EXPECT_EQ(r.info().top_n, 200);
  EXPECT_EQ(r.info().step, 0.75f);
  ASSERT_EQ(r.centroids().size(), 12u);
  EXPECT_EQ(std::memcmp(r.centroids().data(), v.centroids().data(), 12 * sizeof(float)), 0);
  EXPECT_TRUE(std::signbit(r.centroids()[0]));
}

TEST(VocabularyFile, IdIsTheCrcOfTheContents) {
  TempDir dir;
  const std::string path = dir.File("v.vocab");
  Vocabulary v = Sample();
  EXPECT_TRUE(v.id().empty());
  WriteVocabulary(path, v);
  EXPECT_TRUE(std::regex_match(v.id(), std::regex("[0-9a-f]{8}"))) << v.id();
  EXPECT_EQ(ReadVocabulary(path).id(), v.id());
  // Independent route: zlib's CRC-32 of all bytes but the last four, as 8 hex digits.
  const std::vector<uint8_t> bytes = ReadFileBytes(path);
  char hex[9];
  std::snprintf(hex, sizeof hex, "%08x", static_cast<unsigned>(crc32(0, bytes.data(), static_cast<uInt>(bytes.size() - 4))));
  EXPECT_EQ(v.id(), hex);
  // Stable: the same contents give the same id; other contents another one.
  Vocabulary again = Sample();
  WriteVocabulary(dir.File("w.vocab"), again);
  EXPECT_EQ(again.id(), v.id());
  Vocabulary other({"squeezenet1.1_places365", "fire6/concat", 200, 0.75f}, 1, 2, {1, 2});
  WriteVocabulary(dir.File("x.vocab"), other);
  EXPECT_NE(other.id(), v.id());
  EXPECT_EQ(DeserializeVocabulary(SerializeVocabulary(v), "memory").id(), v.id());
}

TEST(VocabularyFile, MissingFile) {
  TempDir dir;
  EXPECT_VPR_ERROR(ReadVocabulary(dir.File("absent.vocab")), "absent.vocab");
}

TEST(VocabularyFile, BadMagic) {
  std::vector<uint8_t> b = SerializeVocabulary(Sample());
  b[0] = 'X';
  EXPECT_VPR_ERROR(DeserializeVocabulary(b, "vocabulary 'v'"), "vocabulary 'v'", "bad magic");
  TempDir dir;
  const std::string text = dir.Write("text.vocab", "name = squeezenet\n");
  EXPECT_VPR_ERROR(ReadVocabulary(text), "text.vocab", "bad magic");
}

// A file cut inside its magic or version is named truncated, not foreign.
TEST(VocabularyFile, AShortFileIsTruncatedNotBadMagic) {
  TempDir dir;
  const std::vector<uint8_t> b = SerializeVocabulary(Sample());
  for (size_t len : {size_t{1}, size_t{5}, size_t{8}, size_t{11}, size_t{20}, size_t{40}}) {
    const std::string path = dir.File("short.vocab");
    WriteFileAtomically(path, std::vector<uint8_t>(b.begin(), b.begin() + len));
    SCOPED_TRACE("length " + std::to_string(len));
    const std::string message = testing::ErrorMessage([&] { ReadVocabulary(path); });
    EXPECT_TRUE(testing::Contains(message, "vocabulary '" + path + "'")) << message;
    EXPECT_TRUE(testing::Contains(message, "truncated")) << message;
    EXPECT_FALSE(testing::Contains(message, "bad magic")) << message;
  }
  WriteFileAtomically(dir.File("empty.vocab"), {});
  EXPECT_VPR_ERROR(ReadVocabulary(dir.File("empty.vocab")), "empty.vocab", "empty file");
}

// A non-finite centroid behind a valid checksum: the error names the file, the word and the dimension.
TEST(VocabularyFile, NonFiniteCentroidNamesTheFile) {
  TempDir dir;
  Vocabulary v = Sample();
  std::vector<uint8_t> b = SerializeVocabulary(v);
  // Centroids start after the header: 28 bytes, then the two strings (4 + 23, 4 + 12).
  const size_t centroids = 28 + 4 + 23 + 4 + 12;
  PutU32(b, centroids + 4 * (1 * 4 + 2), 0x7FC00000u);  // word 1, dimension 2: NaN
  Reseal(b);
  const std::string path = dir.File("nan.vocab");
  WriteFileAtomically(path, b);
  EXPECT_VPR_ERROR(ReadVocabulary(path), "vocabulary '" + path + "'", "centroid of word 1", "non-finite",
                   "dimension 2");
  PutU32(b, centroids, 0x7F800000u);  // word 0, dimension 0: +inf
  Reseal(b);
  EXPECT_VPR_ERROR(DeserializeVocabulary(b, "vocabulary 'mem'"), "vocabulary 'mem'", "centroid of word 0", "inf");
}

TEST(VocabularyFile, OtherVersion) {
  std::vector<uint8_t> b = SerializeVocabulary(Sample());
  PutU32(b, 8, 2);
  Reseal(b);
  EXPECT_VPR_ERROR(DeserializeVocabulary(b, "v"), "version 2");
}

TEST(VocabularyFile, EveryTruncationIsRejected) {
  TempDir dir;
  const std::vector<uint8_t> b = SerializeVocabulary(Sample());
  // Inside the magic, the header, each string, the centroids, the checksum.
  for (size_t len = 0; len < b.size(); ++len) {
    const std::vector<uint8_t> cut(b.begin(), b.begin() + len);
    EXPECT_VPR_ERROR(DeserializeVocabulary(cut, "vocabulary 'cut'"), "vocabulary 'cut'");
  }
  const std::string path = dir.File("cut.vocab");
  WriteFileAtomically(path, std::vector<uint8_t>(b.begin(), b.begin() + b.size() / 2));
  EXPECT_VPR_ERROR(ReadVocabulary(path), "cut.vocab");
}

TEST(VocabularyFile, EveryFlippedByteIsRejected) {
  const std::vector<uint8_t> b = SerializeVocabulary(Sample());
  for (size_t at = 0; at < b.size(); ++at)
    for (uint8_t mask : {0x01, 0x80}) {
      std::vector<uint8_t> c = b;
      c[at] ^= mask;
      SCOPED_TRACE("byte " + std::to_string(at) + " ^ " + std::to_string(mask));
      EXPECT_VPR_ERROR(DeserializeVocabulary(c, "v"), "v");
    }
}

TEST(VocabularyFile, FlippedCentroidByteFailsTheChecksum) {
  std::vector<uint8_t> b = SerializeVocabulary(Sample());
  b[b.size() - 4 - 5] ^= 0x10;  // inside the last centroid
  EXPECT_VPR_ERROR(DeserializeVocabulary(b, "v"), "checksum");
}

TEST(VocabularyFile, AbsurdHeader) {
  const std::vector<uint8_t> good = SerializeVocabulary(Sample());
  for (const auto& [at, value] : std::vector<std::pair<size_t, uint32_t>>{
           {12, 0xFFFFFFFFu}, {12, 0}, {16, 0xFFFFFFFFu}, {16, 0}, {12, 1u << 20}, {16, 1u << 17}}) {
    std::vector<uint8_t> b = good;
    PutU32(b, at, value);
    Reseal(b);
    SCOPED_TRACE("offset " + std::to_string(at) + " value " + std::to_string(value));
    EXPECT_VPR_ERROR(DeserializeVocabulary(b, "v"), "implausible");
  }
  // Plausible but wrong V (2 instead of 3): the centroid size no longer matches.
  std::vector<uint8_t> b = good;
  PutU32(b, 12, 2);
  Reseal(b);
  EXPECT_VPR_ERROR(DeserializeVocabulary(b, "v"), "expected", "V=2");
  // A string length far beyond the file.
  b = good;
  PutU32(b, 28, 0x7FFFFFFFu);
  Reseal(b);
  EXPECT_VPR_ERROR(DeserializeVocabulary(b, "v"), "v");
}

TEST(VocabularyFile, InvalidRegionSettingsRejected) {
  Vocabulary v({"m", "b", 0, 1.0f}, 1, 2, {1, 2});  // N = 0
  EXPECT_VPR_ERROR(DeserializeVocabulary(SerializeVocabulary(v), "v"), "invalid N");
  Vocabulary q({"m", "b", 10, 0.0f}, 1, 2, {1, 2});  // q = 0
  EXPECT_VPR_ERROR(DeserializeVocabulary(SerializeVocabulary(q), "v"), "q=0");
}

TEST(VocabularyFile, TrailingBytesRejected) {
  std::vector<uint8_t> b = SerializeVocabulary(Sample());
  b.insert(b.end() - 4, {0, 0, 0, 0});
  Reseal(b);
  EXPECT_VPR_ERROR(DeserializeVocabulary(b, "v"), "expected");
}

}  // namespace
}  // namespace vpr
