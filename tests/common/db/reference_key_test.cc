// Idempotency keys and what a reference keeps besides its descriptor (common/db/reference_database.h):
// the effective key, FindKey through removal, duplicates and compaction, and the fields surviving a
// durable database's journal, checkpoint and a version 1 journal's conversion.
#include <gtest/gtest.h>

#include <filesystem>

#include "db/db_test_support.h"
#include "db/durable_test_support.h"
#include "db/inverted_word_store.h"
#include "testing/test_support.h"

namespace vpr {
namespace {

namespace fs = std::filesystem;
using testing::RandomDescriptor;
using testing::TempDir;

constexpr int kV = 10, kK = 4;

std::unique_ptr<ReferenceDatabase> Empty() {
  DatabaseOptions options;
  options.vocabulary_id = "vocab-keys";
  options.V = kV;
  options.K = kK;
  options.threads = 1;
  return CreateDatabase(options);
}

ReferenceInfo Info(const std::string& source, int64_t frame, const std::string& key = "") {
  ReferenceInfo info;
  info.source = source;
  info.frame = frame;
  info.key = key;
  return info;
}

TEST(ReferenceKey, TheDefaultKeyIsSourceNewlineFrame) {
  EXPECT_EQ(DefaultReferenceKey("night", 12), "night\n12");
  EXPECT_EQ(DefaultReferenceKey("", -3), "\n-3");
  EXPECT_EQ(EffectiveKey(Info("cam", 7)), "cam\n7");
  EXPECT_EQ(EffectiveKey(Info("cam", 7, "trip-1")), "trip-1");
}

TEST(ReferenceKey, FindKeyFollowsAddsRemovalsAndDuplicates) {
  std::mt19937 rng(4);
  auto db = Empty();
  const ReferenceId a = db->Add(Info("cam", 1), RandomDescriptor(rng, kV, kK, 2));
  const ReferenceId b = db->Add(Info("cam", 2, "trip-b"), RandomDescriptor(rng, kV, kK, 2));
  ReferenceInfo stored;
  ASSERT_TRUE(db->GetInfo(a, &stored));
  EXPECT_EQ(stored.key, "cam\n1");  // the effective key is what is stored
  EXPECT_EQ(db->FindKey("cam\n1"), a);
  EXPECT_EQ(db->FindKey("trip-b"), b);
  EXPECT_EQ(db->FindKey("cam\n2"), 0u);  // b has a key of its own
  EXPECT_EQ(db->FindKey("absent"), 0u);
  // A duplicate (the caller allowed it): the lowest live id answers, then the other once it is gone.
  const ReferenceId c = db->Add(Info("other", 9, "cam\n1"), RandomDescriptor(rng, kV, kK, 1));
  EXPECT_EQ(db->FindKey("cam\n1"), a);
  EXPECT_TRUE(db->Remove(a));
  EXPECT_EQ(db->FindKey("cam\n1"), c);
  EXPECT_EQ(db->RemoveSource("other"), 1u);
  EXPECT_EQ(db->FindKey("cam\n1"), 0u);
  EXPECT_EQ(db->FindKey("trip-b"), b);
}

TEST(ReferenceKey, KeysSurviveCompaction) {
  std::mt19937 rng(5);
  auto db = Empty();
  std::vector<ReferenceId> ids;
  for (int i = 0; i < 40; ++i) ids.push_back(db->Add(Info("s", i), RandomDescriptor(rng, kV, kK, 3)));
  for (int i = 0; i < 30; ++i) ASSERT_TRUE(db->Remove(ids[i]));  // well past a quarter: compacted
  for (int i = 0; i < 40; ++i) EXPECT_EQ(db->FindKey(DefaultReferenceKey("s", i)), i < 30 ? 0u : ids[i]) << i;
}

TEST(ReferenceKey, OverlongFieldsAndBadRegionsAreRefusedNamingThem) {
  std::mt19937 rng(6);
  auto db = Empty();
  ReferenceInfo info = Info("cam", 1);
  info.frame_id.assign(kMaxFrameIdLength + 1, 'f');
  EXPECT_VPR_ERROR(db->Add(info, RandomDescriptor(rng, kV, kK, 1)), "frame_id of 4097 bytes");
  info = Info("cam", 1, std::string(kMaxKeyLength + 1, 'k'));
  EXPECT_VPR_ERROR(db->Add(info, RandomDescriptor(rng, kV, kK, 1)), "idempotency key of 4129 bytes");
  info = Info("cam", 1);
  info.regions.count = 2;
  info.regions.code_bytes = 1;
  info.regions.boxes = {0, 1, 0, 1};
  info.regions.codes = {1, 2};
  EXPECT_VPR_ERROR(db->Add(info, RandomDescriptor(rng, kV, kK, 1)), "4 box bytes for 2 regions");
  EXPECT_EQ(db->size(), 0u);
}

// Every new field goes through the journal and a checkpoint; the journal of the previous format
// (version 1) is replayed and folded into a version 2 snapshot before anything is appended to it.
TEST(ReferenceKey, FieldsSurviveTheJournalAndACheckpoint) {
  TempDir dir;
  testing::Enrolled enrolled;
  {
    DurableDatabase db(testing::Options(dir.path()));
    for (uint64_t seed = 1; seed <= 12; ++seed) testing::AddSeeded(db, seed, &enrolled);
  }
  {
    DurableDatabase db(testing::Options(dir.path()));  // from the journal
    testing::ExpectExactly(db.database(), enrolled);
    EXPECT_EQ(db.database().FindKey("trip-2"), 2u);  // seed 2's own key (seeded_reference.h)
    db.Checkpoint();
  }
  DurableDatabase db(testing::Options(dir.path()));  // from the snapshot
  testing::ExpectExactly(db.database(), enrolled);
  EXPECT_EQ(db.database().FindKey(DefaultReferenceKey("robot-1", -4)), 1u);  // seed 1: source robot-1, frame -4
}

TEST(ReferenceKey, AVersion1JournalIsReplayedAndConvertedAtOpen) {
  TempDir dir;
  const VladDescriptor d1 = testing::DescriptorOf(1), d2 = testing::DescriptorOf(2);
  ReferenceInfo i1 = Info("night", 5), i2 = Info("night", 6);
  i1.id = 1, i1.metadata = "pose 1";
  i2.id = 2;
  std::vector<uint8_t> journal = testing::HandHeader("vocab-d1", testing::kDurableV, testing::kDurableK, 1, 1);
  for (const auto& [info, d] : {std::pair{i1, d1}, std::pair{i2, d2}}) {
    const std::vector<uint8_t> record = testing::HandRecord(1, testing::HandAddPayload(info, d, 1));
    journal.insert(journal.end(), record.begin(), record.end());
  }
  testing::WriteBytes(dir.File("journal.log"), journal, journal.size());
  std::vector<std::string> log;
  DurableDatabaseOptions options = testing::Options(dir.path());
  options.log = [&](const std::string& line) { log.push_back(line); };
  {
    DurableDatabase db(options);
    EXPECT_EQ(db.recovery().replay.adds, 2u);
    EXPECT_TRUE(fs::exists(dir.File("snapshot.vdb")));  // converted by a checkpoint
    EXPECT_EQ(db.journal_records(), 0u);
    ASSERT_GE(log.size(), 2u);  // the conversion, then the checkpoint's own line
    EXPECT_TRUE(testing::Contains(log[log.size() - 2], "format version 1: converting it to version 2"))
        << log[log.size() - 2];
    EXPECT_EQ(db.database().FindKey("night\n6"), 2u);
    ReferenceInfo i3 = Info("night", 7, "k3");
    i3.frame_id = "cam";
    EXPECT_EQ(db.Add(i3, testing::DescriptorOf(3)), 3u);
  }
  // The fresh journal is version 2: its header's version field (after the 8-byte magic) says so.
  EXPECT_EQ(testing::FileBytes(dir.File("journal.log"))[8], 2);
  DurableDatabase db(testing::Options(dir.path()));
  EXPECT_EQ(db.database().size(), 3u);
  ReferenceInfo back;
  ASSERT_TRUE(db.database().GetInfo(1, &back));
  EXPECT_EQ(back.metadata, "pose 1");
  EXPECT_EQ(back.key, "night\n5");
  ASSERT_TRUE(db.database().GetInfo(3, &back));
  EXPECT_EQ(back.key, "k3");
  EXPECT_EQ(back.frame_id, "cam");
}

// A version 1 journal damaged in the middle: refused untouched, salvaged with the option (the damaged
// file kept), and then converted to version 2 like any other.
TEST(ReferenceKey, AVersion1JournalDamagedInTheMiddleIsRefusedOrSalvagedThenConverted) {
  TempDir dir;
  std::vector<uint8_t> journal = testing::HandHeader("vocab-d1", testing::kDurableV, testing::kDurableK, 1, 1);
  std::vector<size_t> ends;
  for (int64_t frame = 1; frame <= 4; ++frame) {
    ReferenceInfo info = Info("night", frame);
    info.id = static_cast<ReferenceId>(frame);
    const std::vector<uint8_t> record =
        testing::HandRecord(1, testing::HandAddPayload(info, testing::DescriptorOf(info.id), 1));
    ends.push_back(journal.size());
    journal.insert(journal.end(), record.begin(), record.end());
  }
  journal[ends[1] + 30] ^= 0x08;  // inside record 2's payload
  testing::WriteBytes(dir.File("journal.log"), journal, journal.size());
  EXPECT_VPR_ERROR(DurableDatabase(testing::Options(dir.path())), "journal.log",
                   "damaged record at byte " + std::to_string(ends[1]), "2 valid records follow it");
  EXPECT_EQ(testing::FileBytes(dir.File("journal.log")), journal);
  DurableDatabaseOptions options = testing::Options(dir.path());
  options.salvage = true;
  {
    DurableDatabase db(options);
    EXPECT_EQ(db.database().Ids(), (std::vector<ReferenceId>{1, 3, 4}));
    EXPECT_EQ(db.database().FindKey("night\n3"), 3u);
    EXPECT_EQ(db.journal_records(), 0u);  // converted by a checkpoint
  }
  EXPECT_EQ(testing::FileBytes(dir.File("journal.log"))[8], 2);
  bool kept = false;
  for (const auto& e : fs::directory_iterator(dir.path()))
    kept = kept || (e.path().filename().string().rfind("journal.log.damaged-", 0) == 0 &&
                    testing::FileBytes(e.path().string()) == journal);
  EXPECT_TRUE(kept) << "the damaged journal is kept, byte for byte";
  DurableDatabase db(testing::Options(dir.path()));
  EXPECT_EQ(db.database().Ids(), (std::vector<ReferenceId>{1, 3, 4}));
}

}  // namespace
}  // namespace vpr
