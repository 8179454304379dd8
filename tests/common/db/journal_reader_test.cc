// Reading and replaying the enrolment journal (common/db/journal_reader.h): every kind of damaged
// tail is reported with its offset and cut off, never loaded; foreign journals are refused.
#include "db/journal_reader.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "db/journal.h"
#include "db/journal_test_support.h"
#include "testing/test_support.h"

namespace vpr {
namespace {

using testing::Contains;
using testing::FileBytes;
using testing::HandBytes;
using testing::HandHeader;
using testing::HandRecord;
using testing::SameReference;
using testing::SeededDescriptor;
using testing::SeededInfo;
using testing::TempDir;
using testing::WriteBytes;

constexpr int kV = 16, kK = 8;
const char kVocabulary[] = "vocab-j1";

std::unique_ptr<ReferenceDatabase> EmptyDatabase(const std::string& vocabulary = kVocabulary, int V = kV) {
  DatabaseOptions o;
  o.vocabulary_id = vocabulary;
  o.V = V;
  o.K = kK;
  o.threads = 1;
  return CreateDatabase(o);
}

ReferenceInfo InfoWithId(ReferenceId id) {
  ReferenceInfo info = SeededInfo(id);
  info.id = id;
  return info;
}
VladDescriptor DescriptorOf(ReferenceId id) { return SeededDescriptor(id, kV, kK, 1 + id % 4); }

// A journal of ADDs 1..n built by hand; `ends` receives the end offset of each record.
std::vector<uint8_t> Journal(int n, std::vector<size_t>* ends) {
  HandBytes j;
  j.Append(HandHeader(kVocabulary, kV, kK, 1));
  ends->assign(1, j.b.size());
  for (ReferenceId id = 1; id <= static_cast<ReferenceId>(n); ++id) {
    j.Append(EncodeJournalAdd(InfoWithId(id), DescriptorOf(id)));
    ends->push_back(j.b.size());
  }
  return j.b;
}

// The database holds exactly ADDs 1..n, with their bytes.
void ExpectAddsUpTo(const ReferenceDatabase& db, ReferenceId n) {
  ASSERT_EQ(db.size(), n);
  for (ReferenceId id = 1; id <= n; ++id) EXPECT_TRUE(SameReference(db, id, InfoWithId(id), DescriptorOf(id)));
  EXPECT_EQ(db.next_id(), n + 1);
}

TEST(JournalReplay, AppliesEveryRecordInOrder) {
  TempDir dir;
  std::vector<size_t> ends;
  HandBytes j;
  j.Append(Journal(5, &ends));
  j.Append(EncodeJournalRemove(2));
  j.Append(EncodeJournalRemove(99));  // absent: a no-op
  j.Append(EncodeJournalRemoveSource(SeededInfo(3).source));  // "robot-0": ids 3 (and 6, not there yet)
  j.Append(EncodeJournalAdd(InfoWithId(6), DescriptorOf(6)));
  j.Append(EncodeJournalAdd(InfoWithId(4), DescriptorOf(4)));  // already present: skipped
  WriteBytes(dir.File("j.log"), j.b, j.b.size());
  auto db = EmptyDatabase();
  const JournalReplay r = ReplayJournal(dir.File("j.log"), *db);
  EXPECT_FALSE(r.stale);
  EXPECT_FALSE(r.damage.has_value());
  EXPECT_EQ(r.records, 10u);
  EXPECT_EQ(r.adds, 6u);
  EXPECT_EQ(r.skipped_adds, 1u);
  EXPECT_EQ(r.removals, 1u);
  EXPECT_EQ(r.source_removals, 1u);
  EXPECT_EQ(r.kept_bytes, j.b.size());
  EXPECT_EQ(db->Ids(), (std::vector<ReferenceId>{1, 4, 5, 6}));
  for (ReferenceId id : {1, 4, 5, 6}) EXPECT_TRUE(SameReference(*db, id, InfoWithId(id), DescriptorOf(id)));
  EXPECT_EQ(db->next_id(), 7u);
}

// Cutting the file anywhere inside the last record keeps exactly the records before it, reports the
// cut at that record's first byte, and truncates the file there.
TEST(JournalReplay, TornTailAtEveryByteOfTheLastRecord) {
  TempDir dir;
  std::vector<size_t> ends;
  const std::vector<uint8_t> full = Journal(3, &ends);
  const std::string path = dir.File("j.log");
  for (size_t length = ends[2] + 1; length <= ends[3]; ++length) {
    WriteBytes(path, full, length);
    auto db = EmptyDatabase();
    const JournalReplay r = ReplayJournal(path, *db);
    if (length == ends[3]) {
      EXPECT_FALSE(r.damage.has_value());
      ExpectAddsUpTo(*db, 3);
      continue;
    }
    ExpectAddsUpTo(*db, 2);
    EXPECT_EQ(r.records, 2u);
    ASSERT_TRUE(r.damage.has_value()) << "length " << length;
    EXPECT_TRUE(r.damage->torn);
    EXPECT_EQ(r.damage->offset, ends[2]);
    EXPECT_EQ(r.damage->dropped_bytes, length - ends[2]);
    EXPECT_EQ(std::filesystem::file_size(path), ends[2]) << "not cut at length " << length;
    EXPECT_TRUE(Contains(r.damage->message, "at byte " + std::to_string(ends[2]))) << r.damage->message;
    EXPECT_TRUE(Contains(r.damage->message, length - ends[2] < kJournalFrameBytes ? "record header cut short"
                                                                                   : "record payload cut short"))
        << r.damage->message;
    EXPECT_TRUE(Contains(r.damage->message, "dropping " + std::to_string(length - ends[2]) + " bytes"));
  }
}

// Any single flipped byte of the last record (frame or payload) is caught and cut.
TEST(JournalReplay, FlippedByteInTheLastRecord) {
  TempDir dir;
  std::vector<size_t> ends;
  const std::vector<uint8_t> full = Journal(3, &ends);
  const std::string path = dir.File("j.log");
  for (size_t at = ends[2]; at < ends[3]; ++at) {
    std::vector<uint8_t> bad = full;
    bad[at] ^= 0x40;
    WriteBytes(path, bad, bad.size());
    auto db = EmptyDatabase();
    const JournalReplay r = ReplayJournal(path, *db);
    ExpectAddsUpTo(*db, 2);
    ASSERT_TRUE(r.damage.has_value()) << "flip at " << at;
    EXPECT_EQ(r.damage->offset, ends[2]);
    EXPECT_EQ(std::filesystem::file_size(path), ends[2]);
    // Outside the length field the damage can only show as a checksum mismatch.
    if (at < ends[2] + 4 || at >= ends[2] + 8) {
      EXPECT_TRUE(Contains(r.damage->reason, "CRC mismatch")) << "flip at " << at << ": " << r.damage->reason;
    }
  }
}

TEST(JournalReplay, DamagedMiddleRecordDropsEverythingFromThere) {
  TempDir dir;
  std::vector<size_t> ends;
  std::vector<uint8_t> bad = Journal(5, &ends);
  bad[ends[2] + 20] ^= 0x01;  // inside record 3's payload
  const std::string path = dir.File("j.log");
  WriteBytes(path, bad, bad.size());
  auto db = EmptyDatabase();
  const JournalReplay r = ReplayJournal(path, *db);
  ExpectAddsUpTo(*db, 2);
  ASSERT_TRUE(r.damage.has_value());
  EXPECT_FALSE(r.damage->torn);
  EXPECT_EQ(r.damage->offset, ends[2]);
  EXPECT_EQ(r.damage->dropped_bytes, ends[5] - ends[2]);
  EXPECT_TRUE(Contains(r.damage->message, "damaged record at byte " + std::to_string(ends[2])));
  EXPECT_TRUE(Contains(r.damage->message, "dropping " + std::to_string(ends[5] - ends[2]) + " bytes"));
  EXPECT_TRUE(Contains(r.damage->message, "CRC mismatch"));
  EXPECT_EQ(FileBytes(path), std::vector<uint8_t>(bad.begin(), bad.begin() + static_cast<long>(ends[2])));
}

TEST(JournalReplay, AbsurdLengthIsCutBeforeAnyAllocation) {
  TempDir dir;
  std::vector<size_t> ends;
  std::vector<uint8_t> bad = Journal(2, &ends);
  HandBytes frame;
  frame.U32(0);
  frame.U32(0xFFFFFFF0u);
  frame.U8(1);
  bad.insert(bad.end(), frame.b.begin(), frame.b.end());
  const std::string path = dir.File("j.log");
  WriteBytes(path, bad, bad.size());
  auto db = EmptyDatabase();
  const JournalReplay r = ReplayJournal(path, *db);
  ExpectAddsUpTo(*db, 2);
  ASSERT_TRUE(r.damage.has_value());
  EXPECT_TRUE(Contains(r.damage->reason, "record length 4294967280 exceeds the largest possible record"))
      << r.damage->reason;
  EXPECT_EQ(std::filesystem::file_size(path), ends[2]);
}

TEST(JournalReplay, ValidChecksumButInvalidContentIsCut) {
  TempDir dir;
  std::vector<size_t> ends;
  std::vector<uint8_t> j = Journal(2, &ends);
  HandBytes payload;  // ADD id 3 (layout 2: no frame_id, key "k", no metadata, no regions), words {5, 2}: unsorted
  payload.U64(3);
  payload.Str("s");
  payload.U64(0);
  payload.U64(0);
  payload.Str("");
  payload.Str("k");
  payload.Str("");
  payload.U32(0);
  payload.U32(0);
  payload.U32(2);
  payload.U32(5);
  payload.U32(2);
  for (int i = 0; i < 2 * kK; ++i) payload.F32(1.f);
  const std::vector<uint8_t> record = HandRecord(1, payload.b);
  j.insert(j.end(), record.begin(), record.end());
  const std::string path = dir.File("j.log");
  WriteBytes(path, j, j.size());
  auto db = EmptyDatabase();
  const JournalReplay r = ReplayJournal(path, *db);
  ExpectAddsUpTo(*db, 2);
  ASSERT_TRUE(r.damage.has_value());
  EXPECT_TRUE(Contains(r.damage->reason, "undecodable record")) << r.damage->reason;
  EXPECT_TRUE(Contains(r.damage->reason, "invalid descriptor")) << r.damage->reason;
}

TEST(JournalReplay, AppendsAfterACutFollowTheLastGoodRecord) {
  TempDir dir;
  std::vector<size_t> ends;
  const std::vector<uint8_t> full = Journal(3, &ends);
  const std::string path = dir.File("j.log");
  WriteBytes(path, full, ends[3] - 5);
  {
    auto db = EmptyDatabase();
    ASSERT_TRUE(ReplayJournal(path, *db).damage.has_value());
  }
  {
    JournalWriter writer(path, 1);
    writer.Append(EncodeJournalAdd(InfoWithId(3), DescriptorOf(3)));
  }
  EXPECT_EQ(FileBytes(path), full);
  auto db = EmptyDatabase();
  const JournalReplay r = ReplayJournal(path, *db);
  EXPECT_FALSE(r.damage.has_value());
  ExpectAddsUpTo(*db, 3);
}

TEST(JournalReplay, RefusesAnotherVocabularyOrShapeAndCutsNothing) {
  TempDir dir;
  std::vector<size_t> ends;
  const std::vector<uint8_t> j = Journal(2, &ends);
  const std::string path = dir.File("j.log");
  WriteBytes(path, j, j.size() - 3);  // damaged too: still nothing may be cut
  auto other = EmptyDatabase("vocab-other");
  EXPECT_VPR_ERROR(ReplayJournal(path, *other), "j.log", "vocabulary 'vocab-j1'", "in use is 'vocab-other'");
  auto wide = EmptyDatabase(kVocabulary, 32);
  EXPECT_VPR_ERROR(ReplayJournal(path, *wide), "shape V=16 K=8", "database has V=32 K=8");
  EXPECT_EQ(other->size() + wide->size(), 0u);
  EXPECT_EQ(std::filesystem::file_size(path), j.size() - 3);
}

TEST(JournalReplay, RefusesADamagedHeader) {
  TempDir dir;
  std::vector<uint8_t> h = HandHeader(kVocabulary, kV, kK, 1);
  h[h.size() - 6] ^= 1;  // inside base next id
  WriteBytes(dir.File("j.log"), h, h.size());
  auto db = EmptyDatabase();
  EXPECT_VPR_ERROR(ReplayJournal(dir.File("j.log"), *db), "header checksum mismatch");
  WriteBytes(dir.File("short.log"), h, 10);
  EXPECT_VPR_ERROR(ReplayJournal(dir.File("short.log"), *db), "short.log", "truncated");
  EXPECT_VPR_ERROR(ReplayJournal(dir.File("absent.log"), *db), "cannot open", "absent.log");
}

TEST(JournalReplay, BaseNextIdDecidesBetweenReplayStaleAndRefusal) {
  TempDir dir;
  HandBytes j;
  j.Append(HandHeader(kVocabulary, kV, kK, 4));
  j.Append(EncodeJournalAdd(InfoWithId(4), DescriptorOf(4)));
  const std::string path = dir.File("j.log");
  WriteBytes(path, j.b, j.b.size());

  auto continues = EmptyDatabase();  // next id 4: the snapshot this journal continues
  continues->RaiseNextId(4);
  const JournalReplay r = ReplayJournal(path, *continues);
  EXPECT_FALSE(r.stale);
  EXPECT_EQ(continues->Ids(), std::vector<ReferenceId>{4});

  auto newer = EmptyDatabase();  // next id 5: a snapshot that already holds this journal
  newer->RaiseNextId(5);
  const JournalReplay stale = ReplayJournal(path, *newer);
  EXPECT_TRUE(stale.stale);
  EXPECT_EQ(stale.records, 0u);
  EXPECT_EQ(newer->size(), 0u);

  auto none = EmptyDatabase();  // next id 1: no snapshot, but the journal continues one
  EXPECT_VPR_ERROR(ReplayJournal(path, *none), "next id is 4", "loaded has 1 (none)", "move the journal away");
  EXPECT_EQ(none->size(), 0u);
}

}  // namespace
}  // namespace vpr
