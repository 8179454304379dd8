// Replaying the enrolment journal (common/db/journal_replay.h) over hand-built journals: a torn tail
// is cut, a damaged tail is cut with its bytes kept, damage with intact records after it is refused
// untouched or salvaged keeping every intact record and the damaged file; foreign journals are refused.
#include "db/journal_replay.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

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

using testing::JournalDescriptor;
using testing::JournalInfo;
using testing::JournalOfAdds;

constexpr int kV = testing::kJournalV, kK = testing::kJournalK;
const char* const kVocabulary = testing::kJournalVocabulary;

std::unique_ptr<ReferenceDatabase> EmptyDatabase(const std::string& vocabulary = kVocabulary, int V = kV) {
  DatabaseOptions o;
  o.vocabulary_id = vocabulary;
  o.V = V;
  o.K = kK;
  o.threads = 1;
  return CreateDatabase(o);
}

ReferenceInfo InfoWithId(ReferenceId id) { return JournalInfo(id); }
VladDescriptor DescriptorOf(ReferenceId id) { return JournalDescriptor(id); }
std::vector<uint8_t> Journal(int n, std::vector<size_t>* ends) { return JournalOfAdds(n, ends); }

// The files in `dir`, by name.
std::set<std::string> FilesIn(const TempDir& dir) {
  std::set<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) names.insert(e.path().filename().string());
  return names;
}

// Ids after a loss: raised past what `lost_bytes` could hold (45 bytes per ADD at least) plus the
// 4096 ids concurrent appenders may take out of file order (docs/formats.md).
ReferenceId RaisedNextId(ReferenceId next, uint64_t lost_bytes) { return next + lost_bytes / 45 + 1 + 4096; }

// The database holds exactly ADDs 1..n, with their bytes, and its next id is `next` (default n + 1).
void ExpectAddsUpTo(const ReferenceDatabase& db, ReferenceId n, ReferenceId next = 0) {
  ASSERT_EQ(db.size(), n);
  for (ReferenceId id = 1; id <= n; ++id) EXPECT_TRUE(SameReference(db, id, InfoWithId(id), DescriptorOf(id)));
  EXPECT_EQ(db.next_id(), next ? next : n + 1);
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
  EXPECT_TRUE(r.damages.empty());
  EXPECT_EQ(r.records, 10u);
  EXPECT_EQ(r.adds, 6u);
  EXPECT_EQ(r.skipped_adds, 1u);
  EXPECT_EQ(r.removals, 1u);
  EXPECT_EQ(r.source_removals, 1u);
  EXPECT_EQ(r.kept_bytes, j.b.size());
  EXPECT_EQ(db->Ids(), (std::vector<ReferenceId>{1, 4, 5, 6}));
  for (ReferenceId id : {1, 4, 5, 6}) EXPECT_TRUE(SameReference(*db, id, InfoWithId(id), DescriptorOf(id)));
  EXPECT_EQ(db->next_id(), 7u);
  // The skipped ADD is counted and named in the log.
  EXPECT_EQ(r.skipped_ids, std::vector<ReferenceId>{4});
  ASSERT_EQ(r.messages.size(), 1u);
  EXPECT_TRUE(Contains(r.messages[0], "1 ADD record skipped, their ids already in the database (4)")) << r.messages[0];
}

// Cutting the file anywhere inside the last record is a proven torn tail: exactly the records before
// it are kept, the cut is reported at that record's first byte, the file is truncated there and no
// copy is made (nothing acknowledged was in it).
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
      EXPECT_TRUE(r.damages.empty());
      ExpectAddsUpTo(*db, 3);
      continue;
    }
    ExpectAddsUpTo(*db, 2);
    EXPECT_EQ(r.records, 2u);
    ASSERT_EQ(r.damages.size(), 1u) << "length " << length;
    EXPECT_TRUE(r.damages[0].torn());
    EXPECT_EQ(r.damages[0].offset, ends[2]);
    EXPECT_EQ(r.damages[0].bytes(), length - ends[2]);
    EXPECT_EQ(r.lost_bytes, 0u);
    EXPECT_EQ(std::filesystem::file_size(path), ends[2]) << "not cut at length " << length;
    EXPECT_EQ(FilesIn(dir), std::set<std::string>{"j.log"});
    ASSERT_EQ(r.messages.size(), 1u);
    const std::string& m = r.messages[0];
    EXPECT_TRUE(Contains(m, "torn tail at byte " + std::to_string(ends[2]))) << m;
    EXPECT_TRUE(Contains(m, length - ends[2] < kJournalFrameBytes ? "record header cut short"
                                                                   : "record payload cut short"))
        << m;
    EXPECT_TRUE(Contains(m, "dropping " + std::to_string(length - ends[2]) + " bytes")) << m;
  }
}

// Any single flipped byte of the last record (frame or payload) leaves a complete record that does
// not check out: not a torn tail. It is cut, its bytes kept in a file named in the log, and ids
// continue above any it could have held.
TEST(JournalReplay, FlippedByteInTheLastRecordIsCutWithACopy) {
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
    SCOPED_TRACE("flip at " + std::to_string(at));
    ASSERT_EQ(db->size(), 2u);
    for (ReferenceId id : {1, 2}) EXPECT_TRUE(SameReference(*db, id, InfoWithId(id), DescriptorOf(id)));
    ASSERT_EQ(r.damages.size(), 1u);
    EXPECT_EQ(r.damages[0].kind, JournalDamage::Kind::kDamagedTail);
    EXPECT_EQ(r.damages[0].offset, ends[2]);
    EXPECT_EQ(std::filesystem::file_size(path), ends[2]);
    ASSERT_FALSE(r.cut_copy.empty());
    EXPECT_EQ(FileBytes(r.cut_copy), std::vector<uint8_t>(bad.begin() + static_cast<long>(ends[2]), bad.end()));
    EXPECT_EQ(r.lost_bytes, ends[3] - ends[2]);
    EXPECT_EQ(r.lost_records, 1u);
    EXPECT_EQ(db->next_id(), RaisedNextId(3, ends[3] - ends[2]));
    // Outside the length field the damage can only show as a checksum mismatch.
    if (at < ends[2] + 4 || at >= ends[2] + 8) {
      EXPECT_TRUE(Contains(r.damages[0].reason, "CRC mismatch")) << r.damages[0].reason;
    }
    std::filesystem::remove(r.cut_copy);
  }
}

TEST(JournalReplay, CompleteLastRecordWithABadChecksumSaysWhatItIs) {
  TempDir dir;
  std::vector<size_t> ends;
  std::vector<uint8_t> bad = Journal(3, &ends);
  bad[ends[2] + 30] ^= 0x01;  // inside the last record's payload
  const std::string path = dir.File("j.log");
  WriteBytes(path, bad, bad.size());
  auto db = EmptyDatabase();
  const JournalReplay r = ReplayJournal(path, *db);
  ASSERT_EQ(r.messages.size(), 3u);
  EXPECT_TRUE(Contains(r.messages[0], "damaged last record at byte " + std::to_string(ends[2]))) << r.messages[0];
  EXPECT_TRUE(Contains(r.messages[0], "a complete record (its length ends exactly at the end of the file)"))
      << r.messages[0];
  EXPECT_TRUE(Contains(r.messages[0], "not a cut-short append, so possibly an acknowledged change")) << r.messages[0];
  EXPECT_EQ(r.cut_copy, path + ".cut-at-" + std::to_string(ends[2]));
  EXPECT_TRUE(Contains(r.messages[1], "bytes cut off are kept in '" + r.cut_copy + "'")) << r.messages[1];
  EXPECT_TRUE(Contains(r.messages[2], "ids continue from " + std::to_string(db->next_id()))) << r.messages[2];
  EXPECT_EQ(FilesIn(dir), (std::set<std::string>{"j.log", "j.log.cut-at-" + std::to_string(ends[2])}));
}

// A length field damaged so that the last record seems to run past the end: the bytes present still
// check out as a whole record, which proves it is not a torn append.
TEST(JournalReplay, DamagedLengthOfTheLastRecordIsNotTakenForATornTail) {
  TempDir dir;
  std::vector<size_t> ends;
  std::vector<uint8_t> bad = Journal(3, &ends);
  bad[ends[2] + 4] += 7;  // length + 7: the payload seems 7 bytes short
  const std::string path = dir.File("j.log");
  WriteBytes(path, bad, bad.size());
  auto db = EmptyDatabase();
  const JournalReplay r = ReplayJournal(path, *db);
  ASSERT_EQ(r.damages.size(), 1u);
  EXPECT_EQ(r.damages[0].kind, JournalDamage::Kind::kDamagedTail);
  EXPECT_TRUE(Contains(r.damages[0].reason, "its length field is damaged")) << r.damages[0].reason;
  EXPECT_FALSE(r.cut_copy.empty());
}

TEST(JournalReplay, DamagedMiddleRecordIsRefusedAndNothingChanges) {
  TempDir dir;
  std::vector<size_t> ends;
  std::vector<uint8_t> bad = Journal(5, &ends);
  bad[ends[2] + 20] ^= 0x01;  // inside record 3's payload
  const std::string path = dir.File("j.log");
  WriteBytes(path, bad, bad.size());
  auto db = EmptyDatabase();
  EXPECT_VPR_ERROR(ReplayJournal(path, *db), "journal '" + path + "'",
                   "damaged record at byte " + std::to_string(ends[2]), "CRC mismatch",
                   "the next valid record starts at byte " + std::to_string(ends[3]), "one record lost",
                   "2 valid records follow it", "Nothing was changed", "--salvage");
  EXPECT_EQ(FileBytes(path), bad);
  EXPECT_EQ(FilesIn(dir), std::set<std::string>{"j.log"});
}

// With salvage: the damaged journal is kept under another name, byte for byte; the journal is
// rewritten with every intact record; the database holds all of them.
TEST(JournalReplay, SalvageKeepsEveryIntactRecordAndTheDamagedFile) {
  TempDir dir;
  std::vector<size_t> ends;
  std::vector<uint8_t> bad = Journal(5, &ends);
  bad[ends[2] + 20] ^= 0x01;
  const std::string path = dir.File("j.log");
  WriteBytes(path, bad, bad.size());
  auto db = EmptyDatabase();
  JournalReplayOptions salvage;
  salvage.salvage = true;
  const JournalReplay r = ReplayJournal(path, *db, salvage);
  EXPECT_EQ(db->Ids(), (std::vector<ReferenceId>{1, 2, 4, 5}));
  for (ReferenceId id : {1, 2, 4, 5}) EXPECT_TRUE(SameReference(*db, id, InfoWithId(id), DescriptorOf(id)));
  EXPECT_EQ(r.records, 4u);
  EXPECT_EQ(r.lost_records, 1u);
  EXPECT_TRUE(r.lost_records_exact);
  EXPECT_EQ(r.lost_bytes, ends[3] - ends[2]);
  EXPECT_EQ(db->next_id(), RaisedNextId(6, ends[3] - ends[2]));
  ASSERT_FALSE(r.damaged_copy.empty());
  EXPECT_TRUE(Contains(r.damaged_copy, path + ".damaged-")) << r.damaged_copy;
  EXPECT_EQ(FileBytes(r.damaged_copy), bad);
  std::vector<uint8_t> kept(bad.begin(), bad.begin() + static_cast<long>(ends[2]));
  kept.insert(kept.end(), bad.begin() + static_cast<long>(ends[3]), bad.end());
  EXPECT_EQ(FileBytes(path), kept);
  EXPECT_EQ(r.kept_bytes, kept.size());
  bool named = false;
  for (const std::string& m : r.messages) named = named || Contains(m, "kept as '" + r.damaged_copy + "'");
  EXPECT_TRUE(named);
  EXPECT_TRUE(Contains(r.messages[1], "salvaged: kept 4 valid records, lost 1 record (")) << r.messages[1];
  // The rewritten journal is whole.
  auto again = EmptyDatabase();
  const JournalReplay clean = ReplayJournal(path, *again);
  EXPECT_TRUE(clean.damages.empty());
  EXPECT_EQ(again->Ids(), (std::vector<ReferenceId>{1, 2, 4, 5}));
}

// A version 1 journal (still read): the same rules. A torn tail is cut; damage in the middle is
// refused untouched, and salvaged keeping every intact record and the damaged file; the journal
// stays version 1 (DurableDatabase converts it with a checkpoint after the replay).
TEST(JournalReplay, Version1JournalTornTailMiddleDamageAndSalvage) {
  TempDir dir;
  std::vector<size_t> ends;
  const std::vector<uint8_t> full = testing::JournalOfAddsV1(5, &ends);
  const std::string torn = dir.File("torn.log");
  WriteBytes(torn, full, ends[5] - 7);
  auto cut = EmptyDatabase();
  const JournalReplay t = ReplayJournal(torn, *cut);
  EXPECT_EQ(t.header.version, 1u);
  ASSERT_EQ(t.damages.size(), 1u);
  EXPECT_TRUE(t.damages[0].torn());
  EXPECT_EQ(t.damages[0].offset, ends[4]);
  EXPECT_EQ(std::filesystem::file_size(torn), ends[4]);
  EXPECT_EQ(cut->Ids(), (std::vector<ReferenceId>{1, 2, 3, 4}));

  std::vector<uint8_t> bad = full;
  bad[ends[2] + 20] ^= 0x01;  // inside record 3's payload
  const std::string path = dir.File("j.log");
  WriteBytes(path, bad, bad.size());
  auto refused = EmptyDatabase();
  EXPECT_VPR_ERROR(ReplayJournal(path, *refused), "damaged record at byte " + std::to_string(ends[2]),
                   "the next valid record starts at byte " + std::to_string(ends[3]), "2 valid records follow it");
  EXPECT_EQ(FileBytes(path), bad);
  auto db = EmptyDatabase();
  JournalReplayOptions salvage;
  salvage.salvage = true;
  const JournalReplay r = ReplayJournal(path, *db, salvage);
  EXPECT_EQ(db->Ids(), (std::vector<ReferenceId>{1, 2, 4, 5}));
  for (ReferenceId id : {1, 2, 4, 5})
    EXPECT_TRUE(SameReference(*db, id, testing::JournalInfoV1(id), DescriptorOf(id))) << id;
  EXPECT_EQ(r.lost_records, 1u);
  EXPECT_EQ(FileBytes(r.damaged_copy), bad);
  std::vector<uint8_t> kept(bad.begin(), bad.begin() + static_cast<long>(ends[2]));
  kept.insert(kept.end(), bad.begin() + static_cast<long>(ends[3]), bad.end());
  EXPECT_EQ(FileBytes(path), kept);
  EXPECT_EQ(FileBytes(path)[8], 1);  // still version 1
}

// A damaged length field in the middle hides where the next record starts: the reader finds it by
// scanning, so nothing after the damage is lost.
TEST(JournalReplay, DamagedLengthInTheMiddleIsResynchronisedByScanning) {
  TempDir dir;
  std::vector<size_t> ends;
  for (uint32_t length : {0xFFFFFF00u, 12345u, 3u}) {
    std::vector<uint8_t> bad = Journal(5, &ends);
    for (int i = 0; i < 4; ++i) bad[ends[2] + 4 + i] = static_cast<uint8_t>(length >> (8 * i));
    const std::string path = dir.File("j" + std::to_string(length) + ".log");
    WriteBytes(path, bad, bad.size());
    SCOPED_TRACE("length " + std::to_string(length));
    auto refused = EmptyDatabase();
    EXPECT_VPR_ERROR(ReplayJournal(path, *refused), "damaged record at byte " + std::to_string(ends[2]),
                     "2 valid records follow it");
    auto db = EmptyDatabase();
    JournalReplayOptions salvage;
    salvage.salvage = true;
    const JournalReplay r = ReplayJournal(path, *db, salvage);
    EXPECT_EQ(db->Ids(), (std::vector<ReferenceId>{1, 2, 4, 5}));
    ASSERT_EQ(r.damages.size(), 1u);
    EXPECT_EQ(r.damages[0].offset, ends[2]);
    EXPECT_EQ(r.damages[0].end, ends[3]);
  }
}

// Two damaged stretches and a torn tail: the salvage keeps the records between them; the torn tail
// is cut and not counted as lost.
TEST(JournalReplay, SalvageOverSeveralDamagedStretchesAndATornTail) {
  TempDir dir;
  std::vector<size_t> ends;
  std::vector<uint8_t> bad = Journal(6, &ends);
  bad[ends[1] + 25] ^= 0x10;  // record 2
  bad[ends[3] + 2] ^= 0x10;   // record 4's checksum
  bad.resize(ends[6] - 3);    // record 6 torn
  const std::string path = dir.File("j.log");
  WriteBytes(path, bad, bad.size());
  auto refused = EmptyDatabase();
  EXPECT_VPR_ERROR(ReplayJournal(path, *refused), "damaged record at byte " + std::to_string(ends[1]),
                   "2 valid records follow it", "(3 damaged stretches in all)");
  auto db = EmptyDatabase();
  JournalReplayOptions salvage;
  salvage.salvage = true;
  const JournalReplay r = ReplayJournal(path, *db, salvage);
  EXPECT_EQ(db->Ids(), (std::vector<ReferenceId>{1, 3, 5}));
  ASSERT_EQ(r.damages.size(), 3u);
  EXPECT_EQ(r.damages[2].kind, JournalDamage::Kind::kTornTail);
  EXPECT_EQ(r.lost_records, 2u);
  EXPECT_EQ(r.lost_bytes, (ends[2] - ends[1]) + (ends[4] - ends[3]));
  std::vector<uint8_t> kept(bad.begin(), bad.begin() + static_cast<long>(ends[1]));
  kept.insert(kept.end(), bad.begin() + static_cast<long>(ends[2]), bad.begin() + static_cast<long>(ends[3]));
  kept.insert(kept.end(), bad.begin() + static_cast<long>(ends[4]), bad.begin() + static_cast<long>(ends[5]));
  EXPECT_EQ(FileBytes(path), kept);
  EXPECT_EQ(FileBytes(r.damaged_copy), bad);
}

TEST(JournalReplay, AbsurdLengthAtTheEndIsCutBeforeAnyAllocation) {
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
  ExpectAddsUpTo(*db, 2, RaisedNextId(3, 9));
  ASSERT_EQ(r.damages.size(), 1u);
  EXPECT_EQ(r.damages[0].kind, JournalDamage::Kind::kDamagedTail);
  EXPECT_TRUE(Contains(r.damages[0].reason, "record length 4294967280 exceeds the largest possible record"))
      << r.damages[0].reason;
  EXPECT_EQ(std::filesystem::file_size(path), ends[2]);
  EXPECT_EQ(FileBytes(r.cut_copy), frame.b);
}

TEST(JournalReplay, ValidChecksumButInvalidContentAtTheEndIsCutWithACopy) {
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
  ExpectAddsUpTo(*db, 2, RaisedNextId(3, record.size()));
  ASSERT_EQ(r.damages.size(), 1u);
  EXPECT_EQ(r.damages[0].kind, JournalDamage::Kind::kDamagedTail);
  EXPECT_TRUE(Contains(r.damages[0].reason, "undecodable record with a valid checksum")) << r.damages[0].reason;
  EXPECT_TRUE(Contains(r.damages[0].reason, "invalid descriptor")) << r.damages[0].reason;
  EXPECT_EQ(FileBytes(r.cut_copy), record);
}

// Zeros after the last record (a file extended before its data reached the disk): said so.
TEST(JournalReplay, ZeroBytesAfterTheLastRecordAreNamed) {
  TempDir dir;
  std::vector<size_t> ends;
  std::vector<uint8_t> j = Journal(2, &ends);
  j.resize(j.size() + 100, 0);
  const std::string path = dir.File("j.log");
  WriteBytes(path, j, j.size());
  auto db = EmptyDatabase();
  const JournalReplay r = ReplayJournal(path, *db);
  ASSERT_EQ(r.damages.size(), 1u);
  EXPECT_EQ(r.damages[0].kind, JournalDamage::Kind::kDamagedTail);
  EXPECT_TRUE(Contains(r.damages[0].reason, "all 100 bytes are zero")) << r.damages[0].reason;
  EXPECT_EQ(std::filesystem::file_size(path), ends[2]);
}

TEST(JournalReplay, AppendsAfterACutFollowTheLastGoodRecord) {
  TempDir dir;
  std::vector<size_t> ends;
  const std::vector<uint8_t> full = Journal(3, &ends);
  const std::string path = dir.File("j.log");
  WriteBytes(path, full, ends[3] - 5);
  {
    auto db = EmptyDatabase();
    ASSERT_EQ(ReplayJournal(path, *db).damages.size(), 1u);
  }
  {
    JournalWriter writer(path, 1);
    writer.Append(EncodeJournalAdd(InfoWithId(3), DescriptorOf(3)));
  }
  EXPECT_EQ(FileBytes(path), full);
  auto db = EmptyDatabase();
  const JournalReplay r = ReplayJournal(path, *db);
  EXPECT_TRUE(r.damages.empty());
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
  EXPECT_VPR_ERROR(ReplayJournal(path, *wide), "holds descriptors of V=16 K=8", "in use has V=32 K=8");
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
