// Little-endian encoding and bounded reads (common/io/byte_io.h).
#include "io/byte_io.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <filesystem>
#include <limits>

#include "testing/test_support.h"

namespace vpr {
namespace {

TEST(ByteIo, Crc32KnownValues) {
  // The standard CRC-32 check value: crc32("123456789") = 0xCBF43926.
  EXPECT_EQ(Crc32("123456789", 9), 0xCBF43926u);
  EXPECT_EQ(Crc32("", 0), 0u);
  // Chaining equals one pass, and agrees with zlib called directly.
  const std::string s = "visual place recognition";
  EXPECT_EQ(Crc32(s.data() + 6, s.size() - 6, Crc32(s.data(), 6)), Crc32(s.data(), s.size()));
  EXPECT_EQ(Crc32(s.data(), s.size()), crc32(0, reinterpret_cast<const Bytef*>(s.data()), s.size()));
}

TEST(ByteIo, LittleEndianLayout) {
  ByteWriter w;
  w.U32(0x01020304u);
  w.I32(-2);         // 0xFFFFFFFE
  w.F32(1.0f);       // 0x3F800000
  w.String("ab");    // length 2 as u32, then the bytes
  w.U64(0x0102030405060708ull);
  const std::vector<uint8_t> want = {4, 3, 2, 1, 0xFE, 0xFF, 0xFF, 0xFF, 0, 0, 0x80, 0x3F, 2, 0, 0, 0, 'a', 'b',
                                     8, 7, 6, 5, 4, 3, 2, 1};
  EXPECT_EQ(w.bytes(), want);
}

TEST(ByteIo, RoundTrip) {
  ByteWriter w;
  const float f[] = {-0.0f, 1e-42f, std::numeric_limits<float>::max(), 3.25f};
  w.U32(7);
  w.I32(-123456);
  w.F64(-2.5e300);
  w.String("fire6/concat");
  w.Floats(f, 4);
  ByteReader r(w.bytes().data(), w.bytes().size(), "test bytes");
  EXPECT_EQ(r.U32(), 7u);
  EXPECT_EQ(r.I32(), -123456);
  EXPECT_EQ(r.F64(), -2.5e300);
  EXPECT_EQ(r.String(100), "fire6/concat");
  float g[4];
  r.Floats(g, 4);
  EXPECT_EQ(std::memcmp(f, g, sizeof f), 0);  // bit-exact, -0 and the denormal included
  EXPECT_EQ(r.remaining(), 0u);
}

TEST(ByteIo, ReadsPastTheEndThrowNamingTheSource) {
  const uint8_t three[] = {1, 2, 3};
  ByteReader r(three, 3, "file 'x.bin'");
  EXPECT_VPR_ERROR(r.U32(), "file 'x.bin'", "truncated");
  ByteReader r2(three, 3, "x");
  float out[1];
  EXPECT_VPR_ERROR(r2.Floats(out, 1), "truncated");
  // A length field far beyond the data: rejected before any allocation.
  ByteWriter w;
  w.U32(0xFFFFFFF0u);
  ByteReader r3(w.bytes().data(), w.bytes().size(), "y");
  EXPECT_VPR_ERROR(r3.String(4096), "exceeds the limit");
  ByteWriter w2;
  w2.U32(10);
  w2.Bytes("abc", 3);
  ByteReader r4(w2.bytes().data(), w2.bytes().size(), "z");
  EXPECT_VPR_ERROR(r4.String(4096), "truncated");
  std::vector<float> big(1);
  ByteReader r5(three, 3, "w");
  EXPECT_VPR_ERROR(r5.Floats(big.data(), size_t(1) << 62), "truncated");
}

TEST(ByteIo, FilesAtomicallyWrittenAndRead) {
  testing::TempDir dir;
  const std::string path = dir.File("data.bin");
  const std::vector<uint8_t> bytes = {0, 1, 2, 255, 10, 13};
  WriteFileAtomically(path, bytes);
  EXPECT_EQ(ReadFileBytes(path), bytes);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  WriteFileAtomically(path, {9});  // replaces
  EXPECT_EQ(ReadFileBytes(path), std::vector<uint8_t>{9});
  EXPECT_VPR_ERROR(ReadFileBytes(dir.File("absent.bin")), "absent.bin");
  EXPECT_VPR_ERROR(WriteFileAtomically(dir.File("no/such/folder/f.bin"), bytes), "no/such/folder");
}

TEST(ByteIo, ReadingAFolderNamesIt) {
  // A folder given where a file is expected: the error must be a vpr::Error naming the path. (libstdc++'s
  // istreambuf_iterator throws std::ios_base::failure "basic_filebuf::underflow ... Is a directory" instead,
  // which names no file and escapes the callers' vpr::Error handling.)
  testing::TempDir dir;
  EXPECT_VPR_ERROR(ReadFileBytes(dir.path()), dir.path());
}

}  // namespace
}  // namespace vpr
