// The descriptor file (common/io/descriptor_file.h): round trip and corruption.
#include "io/descriptor_file.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>

#include "io/byte_io.h"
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

// Writes the sample and returns its bytes.
std::vector<uint8_t> SampleBytes(const TempDir& dir) {
  const std::string path = dir.File("sample.vdesc");
  WriteDescriptorSet(path, Sample());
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
  PutU32(b, 8, 2);  // not resealed
  WriteFileAtomically(dir.File("v2.vdesc"), b);
  const std::string message = testing::ErrorMessage([&] { ReadDescriptorSet(dir.File("v2.vdesc")); });
  EXPECT_TRUE(testing::Contains(message, "v2.vdesc")) << message;
  EXPECT_TRUE(testing::Contains(message, "format version 2 is not supported (this build reads version 1)")) << message;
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
  auto read_with = [&](size_t at, uint32_t value) {
    std::vector<uint8_t> b = good;
    PutU32(b, at, value);
    Reseal(b);
    WriteFileAtomically(path, b);
    return [&] { ReadDescriptorSet(path); };
  };
  EXPECT_VPR_ERROR(read_with(8, 7)(), "version 7");
  EXPECT_VPR_ERROR(read_with(33, 0)(), "implausible V=0");
  EXPECT_VPR_ERROR(read_with(37, 1u << 20)(), "implausible");
  EXPECT_VPR_ERROR(read_with(41, 0xFFFFFFFFu)(), "exceeds the file size");
  EXPECT_VPR_ERROR(read_with(41, 2)(), "trailing bytes");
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
