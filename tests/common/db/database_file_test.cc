// The reference database snapshot (common/db/database_file.h): round trip, a file built by hand
// from docs/formats.md, and every kind of damaged or foreign file.
#include "db/database_file.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>
#include <filesystem>

#include "db/db_test_support.h"
#include "db/journal_test_support.h"
#include "io/byte_io.h"
#include "io/descriptor_file.h"
#include "testing/test_support.h"

namespace vpr {
namespace {

using testing::RandomDescriptor;
using testing::ReferenceAt;
using testing::TempDir;
using testing::TopK;

constexpr int kV = 12, kK = 7;

std::unique_ptr<ReferenceDatabase> Sample(std::mt19937& rng, int n = 25) {
  DatabaseOptions options;
  options.vocabulary_id = "vocab-a1b2";
  options.V = kV;
  options.K = kK;
  options.threads = 1;
  auto db = CreateDatabase(options);
  for (int i = 0; i < n; ++i) {
    ReferenceInfo info;
    info.source = i % 2 ? "robot-1" : "";
    info.frame = -3 + i;
    info.stamp_ns = 1700000000000000000 + i;
    info.metadata = i % 5 ? std::string("x\0y", 3) + std::to_string(i) : "";
    info.frame_id = i % 3 ? "frame-" + std::to_string(i) : "";
    if (i % 7 == 1) info.key = "custom-" + std::to_string(i);
    if (i % 2) info.regions = testing::RandomRegions(rng, 1 + i % 9, i % 4);
    db->Add(info, RandomDescriptor(rng, kV, kK, i % 4 == 0 ? 0 : 1 + i % kV));
  }
  return db;
}

// Little-endian writer for hand-built files, independent of io/byte_io (db/journal_test_support.h).
struct Bytes : testing::HandBytes {
  // Fills in the file size (bytes 12..19) and appends the CRC-32 of everything before it.
  void Seal() {
    const uint64_t size = b.size() + 4;
    for (int i = 0; i < 8; ++i) b[12 + i] = static_cast<uint8_t>(size >> (8 * i));
    U32(static_cast<uint32_t>(crc32(0, b.data(), static_cast<uInt>(b.size()))));
  }
};

// Version 1 unless told: the hostile-file cases below are version-1 files, which are still read.
Bytes Header(const std::string& vocabulary, uint32_t V, uint32_t K, uint64_t next_id, uint64_t count,
             uint32_t version = 1) {
  Bytes h;
  for (char c : std::string("VPRREFDB")) h.b.push_back(static_cast<uint8_t>(c));
  h.U32(version);
  h.U64(0);  // size, sealed later
  h.Str(vocabulary);
  h.U32(V);
  h.U32(K);
  h.U64(next_id);
  h.U64(count);
  return h;
}

std::string Save(const TempDir& dir, const std::vector<uint8_t>& bytes, const std::string& name = "db.snap") {
  // Plain write: the atomic one fsyncs, too slow for the hundreds of files these tests make.
  return dir.Write(name, std::string(bytes.begin(), bytes.end()));
}

void ExpectSameDatabase(const ReferenceDatabase& a, const ReferenceDatabase& b, std::mt19937& rng) {
  EXPECT_EQ(a.vocabulary_id(), b.vocabulary_id());
  EXPECT_EQ(a.V(), b.V());
  EXPECT_EQ(a.K(), b.K());
  EXPECT_EQ(a.next_id(), b.next_id());
  ASSERT_EQ(a.Ids(), b.Ids());
  for (ReferenceId id : a.Ids()) {
    ReferenceInfo x, y;
    VladDescriptor dx, dy;
    ASSERT_TRUE(a.GetInfo(id, &x) && b.GetInfo(id, &y) && a.GetDescriptor(id, &dx) && b.GetDescriptor(id, &dy));
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.source, y.source);
    EXPECT_EQ(x.frame, y.frame);
    EXPECT_EQ(x.stamp_ns, y.stamp_ns);
    EXPECT_EQ(x.metadata, y.metadata);
    EXPECT_EQ(x.frame_id, y.frame_id);
    EXPECT_EQ(x.key, y.key);
    EXPECT_TRUE(x.regions == y.regions) << id;
    EXPECT_EQ(dx.words, dy.words) << id;
    EXPECT_EQ(dx.values, dy.values) << id;
  }
  for (int q = 0; q < 5; ++q) {
    const VladDescriptor query = RandomDescriptor(rng, kV, kK, 2 + q);
    const std::vector<Match> x = a.Search(query, TopK(100)), y = b.Search(query, TopK(100));
    ASSERT_EQ(x.size(), y.size());
    for (size_t i = 0; i < x.size(); ++i) {
      EXPECT_EQ(x[i].id, y[i].id);
      EXPECT_EQ(x[i].score, y[i].score);
    }
  }
}

TEST(DatabaseFile, RoundTripKeepsEverythingAndTheAnswers) {
  TempDir dir;
  std::mt19937 rng(1);
  auto db = Sample(rng);
  db->Remove(25);  // the newest: next_id must still be 26 after reading
  db->Remove(3);
  const std::string path = dir.File("db.snap");
  WriteDatabase(path, *db);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  auto back = ReadDatabase(path, "vocab-a1b2", 2);
  EXPECT_EQ(back->next_id(), 26u);
  EXPECT_EQ(back->size(), 23u);
  ExpectSameDatabase(*db, *back, rng);
  ExpectSameDatabase(*db, *ReadDatabase(path, "", 1), rng);  // empty expected id accepts any
  // Writing the read-back database gives the same bytes.
  WriteDatabase(dir.File("again.snap"), *back);
  EXPECT_EQ(ReadFileBytes(path), ReadFileBytes(dir.File("again.snap")));
}

TEST(DatabaseFile, EmptyDatabaseRoundTrips) {
  TempDir dir;
  std::mt19937 rng(2);
  auto db = Sample(rng, 0);
  db->RaiseNextId(77);
  WriteDatabase(dir.File("e.snap"), *db);
  auto back = ReadDatabase(dir.File("e.snap"), "vocab-a1b2", 1);
  EXPECT_EQ(back->size(), 0u);
  EXPECT_EQ(back->next_id(), 77u);
}

TEST(DatabaseFile, ReadsAVersion2FileBuiltFromTheFormatDescription) {
  TempDir dir;
  Bytes f = Header("hand", 3, 2, 10, 2, 2);
  f.U64(4);  // id
  f.Str("cam");
  f.U64(static_cast<uint64_t>(-2));  // frame
  f.U64(123);                        // stamp_ns
  f.Str("cam_optical");              // frame_id
  f.Str("trip-7");                   // key
  f.Str("meta");
  f.U32(2), f.U32(3);                // 2 regions, 3 code bytes each
  for (uint8_t v : {0, 5, 1, 13, 2, 3, 0, 1}) f.U8(v);        // boxes r0 r1 c0 c1
  for (uint8_t v : {9, 8, 7, 255, 0, 128}) f.U8(v);           // codes
  f.U32(2);  // words 0 and 2
  f.U32(0), f.U32(2);
  for (float v : {1.f, 2.f, 3.f, 4.f}) f.F32(v);
  f.U64(9), f.Str(""), f.U64(0), f.U64(0), f.Str(""), f.Str("\n0"), f.Str(""), f.U32(0), f.U32(0), f.U32(0);
  f.Seal();
  auto db = ReadDatabase(Save(dir, f.b), "hand", 1);
  // And the writer produces exactly these bytes (header patched at the end, CRC combined from the
  // header's and the streamed records': checked here against zlib over the hand-built whole).
  WriteDatabase(dir.File("rewritten.snap"), *db);
  EXPECT_EQ(ReadFileBytes(dir.File("rewritten.snap")), f.b);
  EXPECT_EQ(db->V(), 3);
  EXPECT_EQ(db->K(), 2);
  EXPECT_EQ(db->next_id(), 10u);
  EXPECT_EQ(db->Ids(), (std::vector<ReferenceId>{4, 9}));
  ReferenceInfo info;
  ASSERT_TRUE(db->GetInfo(4, &info));
  EXPECT_EQ(info.source, "cam");
  EXPECT_EQ(info.frame, -2);
  EXPECT_EQ(info.stamp_ns, 123);
  EXPECT_EQ(info.frame_id, "cam_optical");
  EXPECT_EQ(info.key, "trip-7");
  EXPECT_EQ(info.metadata, "meta");
  EXPECT_EQ(info.regions.count, 2);
  EXPECT_EQ(info.regions.code_bytes, 3);
  EXPECT_EQ(info.regions.boxes, (std::vector<uint8_t>{0, 5, 1, 13, 2, 3, 0, 1}));
  EXPECT_EQ(info.regions.codes, (std::vector<uint8_t>{9, 8, 7, 255, 0, 128}));
  EXPECT_EQ(db->FindKey("trip-7"), 4u);
  EXPECT_EQ(db->FindKey("\n0"), 9u);
  VladDescriptor query;
  query.V = 3, query.K = 2, query.words = {2}, query.values = {1, 1};
  const std::vector<Match> top = db->Search(query, TopK(2));  // reference 4: 3 + 4
  ASSERT_EQ(top.size(), 2u);
  EXPECT_EQ(top[0].id, 4u);
  EXPECT_EQ(top[0].score, 7.f);
  EXPECT_EQ(top[1].id, 9u);
  EXPECT_EQ(top[1].score, 0.f);
}

// A file of the previous release: its references come back with the default key, no frame_id and no
// regions, and a rewrite makes a version 2 file of the same references.
TEST(DatabaseFile, ReadsAVersion1FileWithDefaultKeysAndNoRegions) {
  TempDir dir;
  Bytes f = Header("hand", 3, 2, 10, 2);
  f.U64(4), f.Str("cam"), f.U64(static_cast<uint64_t>(-2)), f.U64(123), f.Str("meta");
  f.U32(2), f.U32(0), f.U32(2);
  for (float v : {1.f, 2.f, 3.f, 4.f}) f.F32(v);
  f.U64(9), f.Str(""), f.U64(0), f.U64(0), f.Str(""), f.U32(0);
  f.Seal();
  auto db = ReadDatabase(Save(dir, f.b), "hand", 1);
  ReferenceInfo info;
  ASSERT_TRUE(db->GetInfo(4, &info));
  EXPECT_EQ(info.source, "cam");
  EXPECT_EQ(info.frame, -2);
  EXPECT_EQ(info.metadata, "meta");
  EXPECT_EQ(info.frame_id, "");
  EXPECT_EQ(info.key, "cam\n-2");
  EXPECT_TRUE(info.regions.empty());
  EXPECT_EQ(db->FindKey("cam\n-2"), 4u);
  WriteDatabase(dir.File("v2.snap"), *db);
  const std::vector<uint8_t> v2 = ReadFileBytes(dir.File("v2.snap"));
  EXPECT_EQ(v2[8], 2);  // version field
  auto again = ReadDatabase(dir.File("v2.snap"), "hand", 1);
  std::mt19937 rng(5);
  ReferenceInfo back;
  ASSERT_TRUE(again->GetInfo(4, &back));
  EXPECT_EQ(back.key, "cam\n-2");
  EXPECT_EQ(again->Ids(), db->Ids());
}

TEST(DatabaseFile, AnotherVocabularyIsRefusedNamingBoth) {
  TempDir dir;
  std::mt19937 rng(3);
  WriteDatabase(dir.File("db.snap"), *Sample(rng, 3));
  EXPECT_VPR_ERROR(ReadDatabase(dir.File("db.snap"), "vocab-zzzz", 1), "db.snap", "'vocab-a1b2'", "'vocab-zzzz'");
}

TEST(DatabaseFile, MissingEmptyForeignAndFutureFilesAreNamed) {
  TempDir dir;
  EXPECT_VPR_ERROR(ReadDatabase(dir.File("absent.snap"), "", 1), "absent.snap", "cannot open");
  EXPECT_VPR_ERROR(ReadDatabase(Save(dir, {}), "", 1), "empty file");
  DescriptorSet set;  // another vpr file
  set.vocabulary_id = "v", set.normalization = "global", set.V = 2, set.K = 2;
  WriteDescriptorSet(dir.File("d.desc"), set);
  EXPECT_VPR_ERROR(ReadDatabase(dir.File("d.desc"), "", 1), "d.desc", "bad magic");
  Bytes future = Header("v", 3, 2, 1, 0, 3);
  future.Seal();
  EXPECT_VPR_ERROR(ReadDatabase(Save(dir, future.b), "", 1), "format version 3 is not supported");
}

// Bigger than the writer's 4 MiB buffer: records flushed in several pieces, CRC combined across them.
TEST(DatabaseFile, ASnapshotOfManyBuffersRoundTrips) {
  TempDir dir;
  std::mt19937 rng(8);
  DatabaseOptions options;
  options.vocabulary_id = "vocab-big";
  options.V = 64;
  options.K = 1024;
  options.threads = 1;
  auto db = CreateDatabase(options);
  for (int i = 0; i < 250; ++i) db->Add(ReferenceAt("s", i, i), RandomDescriptor(rng, 64, 1024, 10));
  WriteDatabase(dir.File("big.snap"), *db);
  EXPECT_GT(std::filesystem::file_size(dir.File("big.snap")), size_t{8} << 20);
  const auto back = ReadDatabase(dir.File("big.snap"), "vocab-big", 1);  // checks size and CRC
  ASSERT_EQ(back->Ids(), db->Ids());
  for (ReferenceId id : db->Ids()) {
    VladDescriptor a, b;
    ASSERT_TRUE(db->GetDescriptor(id, &a));
    ASSERT_TRUE(back->GetDescriptor(id, &b));
    ASSERT_EQ(a.words, b.words) << id;
    ASSERT_EQ(a.values, b.values) << id;
  }
  // One flipped byte deep in the records (in a later buffer) fails the combined CRC.
  std::vector<uint8_t> bytes = ReadFileBytes(dir.File("big.snap"));
  bytes[bytes.size() - 1000] ^= 0x40;
  EXPECT_VPR_ERROR(ReadDatabase(Save(dir, bytes, "flipped.snap"), "", 1), "checksum mismatch");
}

TEST(DatabaseFile, TruncationIsReported) {
  TempDir dir;
  std::mt19937 rng(4);
  WriteDatabase(dir.File("db.snap"), *Sample(rng, 4));
  const std::vector<uint8_t> whole = ReadFileBytes(dir.File("db.snap"));
  for (size_t keep : {size_t{5}, size_t{15}, size_t{20}, whole.size() / 2, whole.size() - 1}) {
    const std::vector<uint8_t> cut(whole.begin(), whole.begin() + keep);
    SCOPED_TRACE("kept " + std::to_string(keep) + " bytes");
    EXPECT_VPR_ERROR(ReadDatabase(Save(dir, cut, "cut.snap"), "", 1), "cut.snap", "truncated");
  }
  std::vector<uint8_t> longer = whole;
  longer.push_back(0);
  EXPECT_VPR_ERROR(ReadDatabase(Save(dir, longer, "long.snap"), "", 1), "header declares");
}

TEST(DatabaseFile, EveryFlippedByteIsRejected) {
  TempDir dir;
  std::mt19937 rng(5);
  WriteDatabase(dir.File("db.snap"), *Sample(rng, 3));
  const std::vector<uint8_t> whole = ReadFileBytes(dir.File("db.snap"));
  for (size_t at = 0; at < whole.size(); ++at) {
    std::vector<uint8_t> bad = whole;
    bad[at] ^= 0x10;
    const std::string message = testing::ErrorMessage([&] { ReadDatabase(Save(dir, bad, "bad.snap"), "", 1); });
    const char* expected = at < 8 ? "bad magic" : at < 12 ? "format version" : at < 20 ? "declares" : "checksum";
    EXPECT_TRUE(testing::Contains(message, expected)) << "byte " << at << ": " << message;
  }
}

// Files with a valid checksum whose content lies: every length is bounded before allocating.
TEST(DatabaseFile, AbsurdOrInconsistentContentIsRejected) {
  TempDir dir;
  auto read = [&](Bytes f) {
    f.Seal();
    return testing::ErrorMessage([&] { ReadDatabase(Save(dir, f.b), "", 1); });
  };
  auto record = [](Bytes& f, uint64_t id, std::vector<uint32_t> words) {
    f.U64(id), f.Str("s"), f.U64(0), f.U64(0), f.Str("");
    f.U32(static_cast<uint32_t>(words.size()));
    for (uint32_t u : words) f.U32(u);
    for (size_t i = 0; i < words.size() * 2; ++i) f.F32(0.5f);
  };
  EXPECT_TRUE(testing::Contains(read(Header("v", 0, 2, 1, 0)), "implausible shape V=0"));
  EXPECT_TRUE(testing::Contains(read(Header("v", 3, 1u << 20, 1, 0)), "implausible shape"));
  EXPECT_TRUE(testing::Contains(read(Header("v", 3, 2, 1, uint64_t{1} << 60)), "count 1152921504606846976 exceeds"));
  Bytes huge_words = Header("v", 3, 2, 5, 1);
  huge_words.U64(1), huge_words.Str(""), huge_words.U64(0), huge_words.U64(0), huge_words.Str("");
  huge_words.U32(0xFFFFFFFFu);
  EXPECT_TRUE(testing::Contains(read(huge_words), "claims 4294967295 words of V=3"));
  Bytes huge_source = Header("v", 3, 2, 5, 1);
  huge_source.U64(1), huge_source.U32(0x7FFFFFFFu);
  for (int i = 0; i < 40; ++i) huge_source.U32(0);
  EXPECT_TRUE(testing::Contains(read(huge_source), "exceeds the limit"));
  Bytes few_values = Header("v", 3, 2, 5, 1);
  few_values.U64(1), few_values.Str(""), few_values.U64(0), few_values.U64(0), few_values.Str("");
  few_values.U32(3), few_values.U32(0), few_values.U32(1), few_values.U32(2), few_values.F32(1.f);
  EXPECT_TRUE(testing::Contains(read(few_values), "truncated in reference 1"));
  Bytes unsorted = Header("v", 3, 2, 5, 1);
  record(unsorted, 1, {2, 0});
  EXPECT_TRUE(testing::Contains(read(unsorted), "reference 1): reference database: restore: invalid descriptor"));
  Bytes duplicate = Header("v", 3, 2, 5, 2);
  record(duplicate, 2, {0}), record(duplicate, 2, {1});
  EXPECT_TRUE(testing::Contains(read(duplicate), "reference id 2 is already present"));
  Bytes zero_id = Header("v", 3, 2, 5, 1);
  record(zero_id, 0, {0});
  EXPECT_TRUE(testing::Contains(read(zero_id), "invalid reference id 0"));
  Bytes low_next = Header("v", 3, 2, 4, 1);
  record(low_next, 7, {0});
  EXPECT_TRUE(testing::Contains(read(low_next), "next_id 4 is not above every stored id (7)"));
  Bytes trailing = Header("v", 3, 2, 5, 1);
  record(trailing, 1, {0});
  trailing.U32(0);
  EXPECT_TRUE(testing::Contains(read(trailing), "4 unexpected bytes after the last reference"));
}

}  // namespace
}  // namespace vpr
