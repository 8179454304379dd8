// The descriptor file (common/io/descriptor_file.h): round trip and corruption.
#include "io/descriptor_file.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cstring>

#include "io/byte_io.h"
#include "rerank/region_code.h"
#include "testing/test_support.h"

namespace vpr {
namespace {

using testing::TempDir;

VladDescriptor Make(std::vector<WordId> words, std::vector<float> values) {
  VladDescriptor d;
  d.V = 5, d.K = 2, d.words = std::move(words), d.values = std::move(values);
  return d;
}

DescriptorSet Sample() {
  DescriptorSet s;
  s.vocabulary_id = "0123abcd";
  s.normalization = "intra";
  s.V = 5;
  s.K = 2;
  s.names = {"Image000.jpg", "Image001.jpg", "empty.jpg"};
  s.descriptors = {Make({0, 3}, {0.5f, -0.5f, -0.0f, 1e-40f}), Make({4}, {0.6f, 0.8f}), Make({}, {})};
  return s;
}

void PutU32(std::vector<uint8_t>& b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<uint8_t>(v >> (8 * i));
}
void Reseal(std::vector<uint8_t>& b) {
  PutU32(b, b.size() - 4, static_cast<uint32_t>(crc32(0, b.data(), static_cast<uInt>(b.size() - 4))));
}

// Region signatures for the sample: two regions, none, one.
RegionSignature Signature(std::vector<uint8_t> boxes, uint8_t code_byte) {
  RegionSignature g;
  g.count = static_cast<int>(boxes.size() / 4);
  g.code_bytes = kRegionCodeBytes;
  g.boxes = std::move(boxes);
  g.codes.assign(static_cast<size_t>(g.count) * kRegionCodeBytes, code_byte);
  return g;
}
DescriptorSet SampleWithSignatures() {
  DescriptorSet s = Sample();
  s.region_code = kRegionCodeName;
  s.signatures = {Signature({0, 2, 1, 3, 5, 13, 0, 13}, 0xA5), RegionSignature{}, Signature({1, 2, 1, 2}, 0x0F)};
  s.signatures[0].codes[70] = 0x33;
  return s;
}

// read_with(at, value): reads `good` with the u32 at `at` replaced by `value` and the checksum
// redone (written to `path`), to reach the checks behind the checksum.
auto ResealedReader(const std::vector<uint8_t>& good, const std::string& path) {
  return [&good, path](size_t at, uint32_t value) {
    std::vector<uint8_t> b = good;
    PutU32(b, at, value);
    Reseal(b);
    WriteFileAtomically(path, b);
    return [path] { ReadDescriptorSet(path); };
  };
}

// Writes the sample and returns its bytes.
std::vector<uint8_t> SampleBytes(const TempDir& dir, const DescriptorSet& set = Sample()) {
  const std::string path = dir.File("sample.vdesc");
  WriteDescriptorSet(path, set);
  return ReadFileBytes(path);
}

TEST(DescriptorFile, RoundTripIsBitExact) {
  TempDir dir;
  const std::string path = dir.File("d.vdesc");
  const DescriptorSet s = Sample();
  WriteDescriptorSet(path, s);
  const DescriptorSet r = ReadDescriptorSet(path);
  EXPECT_EQ(r.vocabulary_id, "0123abcd");
  EXPECT_EQ(r.normalization, "intra");
  EXPECT_EQ(r.V, 5);
  EXPECT_EQ(r.K, 2);
  EXPECT_EQ(r.names, s.names);
  ASSERT_EQ(r.descriptors.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(r.descriptors[i].V, 5);
    EXPECT_EQ(r.descriptors[i].K, 2);
    EXPECT_EQ(r.descriptors[i].words, s.descriptors[i].words);
    ASSERT_EQ(r.descriptors[i].values.size(), s.descriptors[i].values.size());
    EXPECT_EQ(std::memcmp(r.descriptors[i].values.data(), s.descriptors[i].values.data(),
                          s.descriptors[i].values.size() * sizeof(float)),
              0);
  }
}

TEST(DescriptorFile, RoundTripWithSignatures) {
  TempDir dir;
  const DescriptorSet s = SampleWithSignatures();
  WriteDescriptorSet(dir.File("s.vdesc"), s);
  const DescriptorSet r = ReadDescriptorSet(dir.File("s.vdesc"));
  EXPECT_EQ(r.region_code, kRegionCodeName);
  ASSERT_EQ(r.signatures.size(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_TRUE(r.signatures[i] == s.signatures[i]) << "signature " << i;
  EXPECT_EQ(r.descriptors[0].words, s.descriptors[0].words);
  // Without signatures the file has none and no code.
  WriteDescriptorSet(dir.File("n.vdesc"), Sample());
  const DescriptorSet n = ReadDescriptorSet(dir.File("n.vdesc"));
  EXPECT_TRUE(n.signatures.empty());
  EXPECT_TRUE(n.region_code.empty());
}

TEST(DescriptorFile, Version1FilesStillLoad) {
  // A version 1 file written byte by byte as docs/formats.md specified it (no signature block).
  std::vector<uint8_t> b;
  auto u32 = [&](uint32_t v) {
    for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
  };
  auto str = [&](const std::string& t) {
    u32(static_cast<uint32_t>(t.size()));
    b.insert(b.end(), t.begin(), t.end());
  };
  auto f32 = [&](float v) {
    uint32_t bits;
    std::memcpy(&bits, &v, 4);
    u32(bits);
  };
  for (char c : std::string("VPRDESCS")) b.push_back(static_cast<uint8_t>(c));
  u32(1);
  str("cafe0123");
  str("global");
  u32(3);  // V
  u32(2);  // K
  u32(2);  // count
  str("a.jpg");
  u32(1);  // one word
  u32(2);  // word 2
  f32(0.6f);
  f32(-0.8f);
  str("b.jpg");
  u32(0);  // no words
  u32(0);  // CRC placeholder
  Reseal(b);
  TempDir dir;
  WriteFileAtomically(dir.File("v1.vdesc"), b);
  const DescriptorSet r = ReadDescriptorSet(dir.File("v1.vdesc"));
  EXPECT_EQ(r.vocabulary_id, "cafe0123");
  EXPECT_EQ(r.normalization, "global");
  EXPECT_EQ(r.names, (std::vector<std::string>{"a.jpg", "b.jpg"}));
  ASSERT_EQ(r.descriptors.size(), 2u);
  EXPECT_EQ(r.descriptors[0].words, std::vector<WordId>{2});
  EXPECT_EQ(r.descriptors[0].values, (std::vector<float>{0.6f, -0.8f}));
  EXPECT_TRUE(r.descriptors[1].empty());
  EXPECT_TRUE(r.signatures.empty());
  EXPECT_TRUE(r.region_code.empty());
}

TEST(DescriptorFile, SignatureCorruptionBehindAValidChecksum) {
  TempDir dir;
  const std::vector<uint8_t> good = SampleBytes(dir, SampleWithSignatures());
  // The signature block follows the descriptors: code name (4 + length), then per descriptor count,
  // code bytes, boxes, codes. Find the first count right after the name.
  const std::string name = kRegionCodeName;
  const size_t name_at = static_cast<size_t>(
      std::search(good.begin(), good.end(), name.begin(), name.end()) - good.begin());
  const size_t count_at = name_at + name.size();
  const std::string path = dir.File("g.vdesc");
  const auto read_with = ResealedReader(good, path);
  EXPECT_VPR_ERROR(read_with(count_at, 2000)(), "signature 0", "Image000.jpg", "2000 regions");
  EXPECT_VPR_ERROR(read_with(count_at + 4, 1000)(), "signature 0", "1000-byte codes");
  EXPECT_VPR_ERROR(read_with(count_at, 1000)(), "signature 0", "needs", "truncated or corrupt");
  EXPECT_VPR_ERROR(read_with(count_at + 4, 63)(), "g.vdesc");  // code bytes that do not add up
  // The first box's rows 0..2 made 2..2: empty.
  std::vector<uint8_t> b = good;
  b[count_at + 8] = 2;
  Reseal(b);
  WriteFileAtomically(path, b);
  EXPECT_VPR_ERROR(ReadDescriptorSet(path), "signature 0", "empty box");
}

TEST(DescriptorFile, EveryTruncationAndFlipOfSignaturesIsRejected) {
  TempDir dir;
  const std::vector<uint8_t> b = SampleBytes(dir, SampleWithSignatures());
  const std::string path = dir.File("cut.vdesc");
  for (size_t len = 0; len < b.size(); ++len) {
    WriteFileAtomically(path, std::vector<uint8_t>(b.begin(), b.begin() + len));
    SCOPED_TRACE("length " + std::to_string(len));
    EXPECT_VPR_ERROR(ReadDescriptorSet(path), "cut.vdesc");
  }
  for (size_t at = 0; at < b.size(); at += 3) {
    std::vector<uint8_t> c = b;
    c[at] ^= 0x40;
    WriteFileAtomically(path, c);
    SCOPED_TRACE("byte " + std::to_string(at));
    EXPECT_VPR_ERROR(ReadDescriptorSet(path), "cut.vdesc");
  }
}

TEST(DescriptorFile, EmptySet) {
  TempDir dir;
  DescriptorSet s = Sample();
  s.names.clear();
  s.descriptors.clear();
  WriteDescriptorSet(dir.File("e.vdesc"), s);
  EXPECT_TRUE(ReadDescriptorSet(dir.File("e.vdesc")).descriptors.empty());
}

TEST(DescriptorFile, WriteRejectsInconsistentSet) {
  TempDir dir;
  DescriptorSet s = Sample();
  s.names.pop_back();
  EXPECT_VPR_ERROR(WriteDescriptorSet(dir.File("a.vdesc"), s), "2 names", "3 descriptors");
  s = Sample();
  s.descriptors[1].V = 6;
  EXPECT_VPR_ERROR(WriteDescriptorSet(dir.File("b.vdesc"), s), "descriptor 1", "V=6");
  s = SampleWithSignatures();
  s.signatures.pop_back();
  EXPECT_VPR_ERROR(WriteDescriptorSet(dir.File("a.vdesc"), s), "2 region signatures", "3 descriptors");
  s = SampleWithSignatures();
  s.region_code.clear();
  EXPECT_VPR_ERROR(WriteDescriptorSet(dir.File("b.vdesc"), s), "region code ''", "3 signatures");
  s = SampleWithSignatures();
  s.signatures[2].boxes[1] = 1;  // rows 1..1: empty
  EXPECT_VPR_ERROR(WriteDescriptorSet(dir.File("c.vdesc"), s), "signature 2", "empty box");
}

TEST(DescriptorFile, MissingFileAndBadMagic) {
  TempDir dir;
  EXPECT_VPR_ERROR(ReadDescriptorSet(dir.File("absent.vdesc")), "absent.vdesc");
  std::vector<uint8_t> b = SampleBytes(dir);
  b[3] ^= 0x20;
  WriteFileAtomically(dir.File("m.vdesc"), b);
  EXPECT_VPR_ERROR(ReadDescriptorSet(dir.File("m.vdesc")), "m.vdesc", "bad magic");
  WriteFileAtomically(dir.File("short.vdesc"), {'V', 'P'});
  EXPECT_VPR_ERROR(ReadDescriptorSet(dir.File("short.vdesc")), "short.vdesc");
}

// A file of another format version is named as such even though its checksum (of another layout)
// does not match: the version is read before the checksum.
TEST(DescriptorFile, AnotherVersionSaysSoNotChecksumMismatch) {
  TempDir dir;
  std::vector<uint8_t> b = SampleBytes(dir);
  PutU32(b, 8, 3);  // not resealed
  WriteFileAtomically(dir.File("v3.vdesc"), b);
  const std::string message = testing::ErrorMessage([&] { ReadDescriptorSet(dir.File("v3.vdesc")); });
  EXPECT_TRUE(testing::Contains(message, "v3.vdesc")) << message;
  EXPECT_TRUE(testing::Contains(message, "format version 3 is not supported (this build reads versions 1 and 2)"))
      << message;
  EXPECT_FALSE(testing::Contains(message, "checksum")) << message;
  WriteFileAtomically(dir.File("cut.vdesc"), {'V', 'P', 'R', 'D', 'E'});
  EXPECT_VPR_ERROR(ReadDescriptorSet(dir.File("cut.vdesc")), "cut.vdesc", "truncated");
}

TEST(DescriptorFile, EveryTruncationIsRejected) {
  TempDir dir;
  const std::vector<uint8_t> b = SampleBytes(dir);
  const std::string path = dir.File("cut.vdesc");
  for (size_t len = 0; len < b.size(); ++len) {
    WriteFileAtomically(path, std::vector<uint8_t>(b.begin(), b.begin() + len));
    SCOPED_TRACE("length " + std::to_string(len));
    EXPECT_VPR_ERROR(ReadDescriptorSet(path), "cut.vdesc");
  }
}

TEST(DescriptorFile, EveryFlippedByteIsRejected) {
  TempDir dir;
  const std::vector<uint8_t> b = SampleBytes(dir);
  const std::string path = dir.File("flip.vdesc");
  for (size_t at = 0; at < b.size(); ++at) {
    std::vector<uint8_t> c = b;
    c[at] ^= 0x04;
    WriteFileAtomically(path, c);
    SCOPED_TRACE("byte " + std::to_string(at));
    EXPECT_VPR_ERROR(ReadDescriptorSet(path), "flip.vdesc");
  }
}

// Corruptions behind a valid checksum, to reach the checks after it. Layout: magic 8, version 4, vocabulary
// id (4 + 8), normalisation (4 + 5), V 4 (offset 33), K 4 (37), count 4 (41), then per descriptor: name,
// word count, words, values.
TEST(DescriptorFile, ResealedCorruption) {
  TempDir dir;
  const std::vector<uint8_t> good = SampleBytes(dir);
  const std::string path = dir.File("r.vdesc");
  const auto read_with = ResealedReader(good, path);
  EXPECT_VPR_ERROR(read_with(8, 7)(), "version 7");
  EXPECT_VPR_ERROR(read_with(33, 0)(), "implausible V=0");
  EXPECT_VPR_ERROR(read_with(37, 1u << 20)(), "implausible");
  EXPECT_VPR_ERROR(read_with(41, 0xFFFFFFFFu)(), "exceeds the file size");
  // Two descriptors claimed: the third one's bytes are read as the signature block and run out.
  EXPECT_VPR_ERROR(read_with(41, 2)(), "r.vdesc", "truncated");
  // First descriptor: name at 45 (4 + 12 bytes), word count at 61, words at 65 and 69.
  EXPECT_VPR_ERROR(read_with(61, 6)(), "descriptor 0", "6 words of V=5");
  EXPECT_VPR_ERROR(read_with(65, 4)(), "descriptor 0", "Image000.jpg", "ascending");  // words 4, 3
  EXPECT_VPR_ERROR(read_with(69, 5)(), "descriptor 0", "word id 5");
  EXPECT_VPR_ERROR(read_with(73, 0x7FC00000u)(), "descriptor 0", "non-finite");  // a NaN value
}

TEST(DescriptorFile, ReadValidatesDescriptorsWrittenUnchecked) {
  TempDir dir;
  DescriptorSet s = Sample();
  s.descriptors[1] = Make({3, 1}, {1, 2, 3, 4});  // unsorted words: the writer does not check
  WriteDescriptorSet(dir.File("u.vdesc"), s);
  EXPECT_VPR_ERROR(ReadDescriptorSet(dir.File("u.vdesc")), "u.vdesc", "descriptor 1", "Image001.jpg", "ascending");
}

}  // namespace
}  // namespace vpr
