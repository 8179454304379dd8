// Removal from the reference database (common/db/inverted_word_store.h): removed ids never come
// back, ids are not reused, and compaction leaves answers identical to a fresh database.
#include "db/inverted_word_store.h"

#include <gtest/gtest.h>

#include "db/db_test_support.h"
#include "testing/test_support.h"

namespace vpr {
namespace {

using testing::IdsOf;
using testing::RandomDescriptor;
using testing::TopK;

constexpr int kV = 24, kK = 40, kWords = 6;

DatabaseOptions Options() {
  DatabaseOptions options;
  options.vocabulary_id = "vocab-test";
  options.V = kV;
  options.K = kK;
  options.threads = 1;
  return options;
}

ReferenceInfo Info(const std::string& source, int64_t frame) {
  ReferenceInfo info;
  info.source = source;
  info.frame = frame;
  info.metadata = "m" + std::to_string(frame);
  return info;
}

struct Filled {
  std::unique_ptr<InvertedWordStore> db = std::make_unique<InvertedWordStore>(Options());
  std::vector<VladDescriptor> descriptors;  // by id - 1
};

// n references; reference i (id i + 1) from source "s<i % 3>".
Filled Fill(int n, std::mt19937& rng) {
  Filled f;
  for (int i = 0; i < n; ++i) {
    f.descriptors.push_back(RandomDescriptor(rng, kV, kK, kWords));
    f.db->Add(Info("s" + std::to_string(i % 3), i), f.descriptors.back());
  }
  return f;
}

// A database built from scratch holding only what `db` still holds, under the same ids.
std::unique_ptr<InvertedWordStore> FreshCopy(const InvertedWordStore& db, const std::vector<VladDescriptor>& all) {
  auto fresh = std::make_unique<InvertedWordStore>(Options());
  for (ReferenceId id : db.Ids()) {
    ReferenceInfo info;
    EXPECT_TRUE(db.GetInfo(id, &info));
    fresh->Restore(info, all[id - 1]);
  }
  return fresh;
}

// Same ids, in the same order, with bit-identical scores, for several queries and k.
void ExpectSameAnswers(const ReferenceDatabase& a, const ReferenceDatabase& b, std::mt19937& rng) {
  for (int q = 0; q < 6; ++q) {
    const VladDescriptor query = RandomDescriptor(rng, kV, kK, kWords + q);
    for (int k : {1, 5, 1000}) {
      const std::vector<Match> x = a.Search(query, TopK(k)), y = b.Search(query, TopK(k));
      ASSERT_EQ(x.size(), y.size()) << "k=" << k;
      for (size_t i = 0; i < x.size(); ++i) {
        EXPECT_EQ(x[i].id, y[i].id) << "query " << q << " k=" << k << " rank " << i;
        EXPECT_EQ(x[i].score, y[i].score) << "query " << q << " k=" << k << " rank " << i;
      }
    }
  }
}

TEST(ReferenceDatabaseRemoval, RemovedIdsAreNeverReturnedNorReused) {
  std::mt19937 rng(1);
  Filled f = Fill(20, rng);
  EXPECT_TRUE(f.db->Remove(5));
  EXPECT_FALSE(f.db->Remove(5));
  EXPECT_FALSE(f.db->Remove(21));
  EXPECT_FALSE(f.db->Remove(0));
  EXPECT_EQ(f.db->size(), 19u);
  EXPECT_EQ(f.db->dead_slots(), 1u);  // a tombstone below the compaction threshold
  ReferenceInfo info;
  VladDescriptor d;
  EXPECT_FALSE(f.db->GetInfo(5, &info));
  EXPECT_FALSE(f.db->GetDescriptor(5, &d));
  // Searching with reference 5's own descriptor: it would be first, but it is gone.
  const std::vector<Match> all = f.db->Search(f.descriptors[4], TopK(100));
  EXPECT_EQ(all.size(), 19u);
  for (const Match& m : all) EXPECT_NE(m.id, 5u);
  EXPECT_TRUE(f.db->Remove(20));
  EXPECT_EQ(f.db->Add(Info("s0", 99), f.descriptors[4]), 21u);  // not 5, not 20
  EXPECT_EQ(f.db->Search(f.descriptors[4], TopK(1))[0].id, 21u);
}

TEST(ReferenceDatabaseRemoval, RemoveSourceRemovesExactlyThatSource) {
  std::mt19937 rng(2);
  Filled f = Fill(30, rng);
  EXPECT_EQ(f.db->RemoveSource("nobody"), 0u);
  EXPECT_EQ(f.db->RemoveSource("s1"), 10u);
  EXPECT_EQ(f.db->RemoveSource("s1"), 0u);
  EXPECT_EQ(f.db->size(), 20u);
  for (ReferenceId id : f.db->Ids()) EXPECT_NE((id - 1) % 3, 1u) << id;
  SearchParams only_s1 = TopK(10);
  only_s1.include_sources = {"s1"};
  EXPECT_TRUE(f.db->Search(f.descriptors[1], only_s1).empty());
  // A third of the slots died: compacted at once.
  EXPECT_EQ(f.db->dead_slots(), 0u);
  // The source can enrol again.
  const ReferenceId id = f.db->Add(Info("s1", 100), f.descriptors[1]);
  EXPECT_EQ(IdsOf(f.db->Search(f.descriptors[1], only_s1)), std::vector<ReferenceId>{id});
}

TEST(ReferenceDatabaseRemoval, TombstonesAndCompactionAnswerLikeAFreshDatabase) {
  std::mt19937 rng(3);
  Filled f = Fill(80, rng);
  // 13 of 80 dead (3, 9, ..., 75): below a quarter, kept as tombstones.
  for (ReferenceId id = 3; id <= 80; id += 6) ASSERT_TRUE(f.db->Remove(id));
  ASSERT_EQ(f.db->dead_slots(), 13u);
  ExpectSameAnswers(*f.db, *FreshCopy(*f.db, f.descriptors), rng);
  // The 20th dead slot reaches a quarter: compacted.
  for (ReferenceId id = 2; f.db->dead_slots() != 0; id += 6) ASSERT_TRUE(f.db->Remove(id)) << id;
  EXPECT_EQ(f.db->size(), 60u);
  ExpectSameAnswers(*f.db, *FreshCopy(*f.db, f.descriptors), rng);
  // And tombstones again on the compacted layout.
  ASSERT_TRUE(f.db->Remove(4));
  ASSERT_EQ(f.db->dead_slots(), 1u);
  ExpectSameAnswers(*f.db, *FreshCopy(*f.db, f.descriptors), rng);
  // Survivors read back unchanged after their rows moved.
  for (ReferenceId id : f.db->Ids()) {
    VladDescriptor d;
    ASSERT_TRUE(f.db->GetDescriptor(id, &d));
    EXPECT_EQ(d.words, f.descriptors[id - 1].words) << id;
    EXPECT_EQ(d.values, f.descriptors[id - 1].values) << id;
    ReferenceInfo info;
    ASSERT_TRUE(f.db->GetInfo(id, &info));
    EXPECT_EQ(info.frame, static_cast<int64_t>(id - 1));
  }
  // Adds after compaction land behind the survivors and are found.
  const ReferenceId id = f.db->Add(Info("s9", 7), f.descriptors[2]);  // a copy of removed reference 3
  EXPECT_EQ(f.db->Search(f.descriptors[2], TopK(1))[0].id, id);
  // Removing everything leaves an empty, working database.
  for (ReferenceId left : f.db->Ids()) f.db->Remove(left);
  EXPECT_EQ(f.db->size(), 0u);
  EXPECT_TRUE(f.db->Search(f.descriptors[0], TopK(3)).empty());
  EXPECT_EQ(f.db->Add(Info("s0", 1), f.descriptors[0]), id + 1);
}

// Memory(): the values are rows x K x 4 bytes (2 in half precision), counted by hand; a removed
// reference's rows stay until compaction, its signature goes at once.
TEST(ReferenceDatabaseMemory, CountsValuesAndSignaturesExactly) {
  RegionSignature signature;  // 3 regions: 3 x 4 box bytes + 3 x 2 code bytes = 18 bytes
  signature.count = 3;
  signature.code_bytes = 2;
  signature.boxes = {0, 1, 0, 1, 1, 2, 1, 2, 2, 3, 2, 3};
  signature.codes = {1, 2, 3, 4, 5, 6};
  for (bool half : {false, true}) {
    SCOPED_TRACE(half ? "half precision" : "float32");
    DatabaseOptions options = Options();
    options.half_precision = half;
    InvertedWordStore db(options);
    std::mt19937 rng(21);
    const uint64_t value = half ? 2 : 4;
    EXPECT_EQ(db.Memory().value_bytes, 0u);
    for (int i = 0; i < 8; ++i) {
      ReferenceInfo info = Info("s", i);
      if (i == 6 || i == 7) info.regions = signature;
      db.Add(info, RandomDescriptor(rng, kV, kK, kWords));
    }
    DatabaseMemory m = db.Memory();
    EXPECT_EQ(m.value_bytes, 8 * kWords * kK * value);
    EXPECT_EQ(m.signature_bytes, 36u);
    EXPECT_GT(m.total_bytes, m.value_bytes + m.signature_bytes);
    EXPECT_EQ(m.total_bytes, db.memory_bytes());
    // 1 dead of 8 slots: no compaction yet (a quarter dead triggers it), its rows still held.
    ASSERT_TRUE(db.Remove(1));
    m = db.Memory();
    EXPECT_EQ(m.value_bytes, 8 * kWords * kK * value);
    EXPECT_EQ(m.signature_bytes, 36u);
    // 2 dead of 8: compacted, 6 references' rows left; one signature left.
    ASSERT_TRUE(db.Remove(8));
    EXPECT_EQ(db.dead_slots(), 0u);
    m = db.Memory();
    EXPECT_EQ(m.value_bytes, 6 * kWords * kK * value);
    EXPECT_EQ(m.signature_bytes, 18u);
    EXPECT_EQ(db.RemoveSource("s"), 6u);
    EXPECT_EQ(db.Memory().signature_bytes, 0u);
  }
}

}  // namespace
}  // namespace vpr
