// The crash-safe database (common/db/durable_database.h): what was acknowledged is there after a
// reopen, bit for bit, through removals, damaged journals and concurrent appenders; foreign files
// are refused; ids are never handed out twice. Checkpoints: durable_database_checkpoint_test.cc.
#include "db/durable_database.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <thread>

#include "db/durable_test_support.h"
#include "db/half_float.h"
#include "db/inverted_word_store.h"
#include "testing/test_support.h"

namespace vpr {
namespace {

namespace fs = std::filesystem;
using testing::AddSeeded;
using testing::Contains;
using testing::DescriptorOf;
using testing::Enrolled;
using testing::ExpectExactly;
using testing::Options;
using testing::SameReference;
using testing::SeededDescriptor;
using testing::SeededInfo;
using testing::TempDir;

constexpr int kV = testing::kDurableV, kK = testing::kDurableK;

TEST(DurableDatabase, EverythingAcknowledgedIsThereAfterReopen) {
  TempDir dir;
  Enrolled enrolled;
  {
    DurableDatabase db(Options(dir.path()));
    EXPECT_FALSE(db.recovery().snapshot_loaded);
    EXPECT_FALSE(db.recovery().journal_found);
    for (uint64_t seed = 10; seed < 40; ++seed) EXPECT_EQ(AddSeeded(db, seed, &enrolled), seed - 9);
    EXPECT_EQ(db.journal_records(), 30u);
    EXPECT_EQ(db.journal_bytes(), fs::file_size(db.journal_path()));
  }
  EXPECT_FALSE(fs::exists(dir.File("snapshot.vdb")));  // no checkpoint: all of it is in the journal
  DurableDatabase db(Options(dir.path()));
  EXPECT_TRUE(db.recovery().journal_found);
  EXPECT_EQ(db.recovery().replay.adds, 30u);
  EXPECT_TRUE(db.recovery().messages.empty());
  ExpectExactly(db.database(), enrolled);
  EXPECT_EQ(db.database().next_id(), 31u);
  EXPECT_EQ(db.journal_records(), 30u);  // counted towards the next checkpoint
}

TEST(DurableDatabase, RemovalsAreReplayed) {
  TempDir dir;
  Enrolled enrolled;
  {
    DurableDatabase db(Options(dir.path()));
    for (uint64_t seed = 0; seed < 9; ++seed) AddSeeded(db, seed, &enrolled);  // ids 1..9, sources robot-(seed%3)
    EXPECT_TRUE(db.Remove(2));
    enrolled.erase(2);
    EXPECT_FALSE(db.Remove(2));   // already gone: nothing journalled
    EXPECT_FALSE(db.Remove(77));  // never there
    EXPECT_EQ(db.RemoveSource("robot-2"), 3u);  // seeds 2, 5, 8 = ids 3, 6, 9
    for (ReferenceId id : {3, 6, 9}) enrolled.erase(id);
    EXPECT_EQ(db.RemoveSource("nobody"), 0u);
    EXPECT_EQ(db.journal_records(), 9u + 1 + 2);
  }
  DurableDatabase db(Options(dir.path()));
  EXPECT_EQ(db.recovery().replay.removals, 1u);
  EXPECT_EQ(db.recovery().replay.source_removals, 3u);
  ExpectExactly(db.database(), enrolled);
}

TEST(DurableDatabase, IdsAreNeverReusedAfterReopen) {
  TempDir dir;
  Enrolled enrolled;
  {
    DurableDatabase db(Options(dir.path()));
    for (uint64_t seed = 0; seed < 5; ++seed) AddSeeded(db, seed, &enrolled);
    EXPECT_TRUE(db.Remove(5));  // the newest
  }
  {
    DurableDatabase db(Options(dir.path()));
    EXPECT_EQ(db.Add(SeededInfo(50), DescriptorOf(50)), 6u);
    EXPECT_TRUE(db.Remove(6));
    db.Checkpoint();  // a snapshot whose newest ids are all removed
  }
  DurableDatabase db(Options(dir.path()));
  EXPECT_EQ(db.database().Ids(), (std::vector<ReferenceId>{1, 2, 3, 4}));
  EXPECT_EQ(db.Add(SeededInfo(51), DescriptorOf(51)), 7u);
}

TEST(DurableDatabase, TornJournalTailIsReportedCutAndAppendedAfter) {
  TempDir dir;
  Enrolled enrolled;
  std::string journal;
  {
    DurableDatabase db(Options(dir.path()));
    for (uint64_t seed = 0; seed < 3; ++seed) AddSeeded(db, seed, &enrolled);
    journal = db.journal_path();
  }
  const uintmax_t full = fs::file_size(journal);
  fs::resize_file(journal, full - 7);  // the last ADD loses its end
  enrolled.erase(3);
  std::vector<std::string> logged;
  DurableDatabaseOptions o = Options(dir.path());
  o.log = [&](const std::string& line) { logged.push_back(line); };
  {
    DurableDatabase db(o);
    const RecoveryReport& r = db.recovery();
    ASSERT_EQ(r.replay.damages.size(), 1u);
    EXPECT_TRUE(r.replay.damages[0].torn());
    ASSERT_EQ(r.messages.size(), 1u);
    EXPECT_TRUE(Contains(r.messages[0], "torn tail at byte")) << r.messages[0];
    ASSERT_EQ(logged.size(), 1u);
    EXPECT_TRUE(Contains(logged[0], r.messages[0]));
    ExpectExactly(db.database(), enrolled);
    EXPECT_EQ(fs::file_size(journal), r.replay.kept_bytes);
    // Id 3 was never acknowledged; the counter goes on from the journal's good records.
    EXPECT_EQ(AddSeeded(db, 3, &enrolled), 3u);
  }
  DurableDatabase db(Options(dir.path()));
  EXPECT_TRUE(db.recovery().replay.damages.empty());
  ExpectExactly(db.database(), enrolled);
}

TEST(DurableDatabase, AnotherVocabularyIsRefusedNamingBoth) {
  TempDir dir;  // one per test: two folders inside it
  const std::string journal_only = dir.File("journal_only"), with_snapshot = dir.File("with_snapshot");
  {
    DurableDatabase a(Options(journal_only));
    a.Add(SeededInfo(1), DescriptorOf(1));
    DurableDatabase b(Options(with_snapshot));
    b.Add(SeededInfo(1), DescriptorOf(1));
    b.Checkpoint();
  }
  EXPECT_VPR_ERROR(DurableDatabase(Options(journal_only, "vocab-zz")), "journal.log", "vocabulary 'vocab-d1'",
                   "'vocab-zz'");
  EXPECT_VPR_ERROR(DurableDatabase(Options(with_snapshot, "vocab-zz")), "snapshot.vdb", "vocab-d1", "vocab-zz");
  DurableDatabaseOptions wide = Options(journal_only);
  wide.database.V = 2 * kV;
  EXPECT_VPR_ERROR(DurableDatabase(wide), "holds descriptors of V=16 K=8", "in use has V=32 K=8", "V differs");
}

// A snapshot of another K (features of another layer) says so, with both shapes and ids, before it is
// loaded; the journal of another K too.
TEST(DurableDatabase, ASnapshotOfAnotherKSaysSo) {
  TempDir dir;
  {
    DurableDatabase db(Options(dir.path()));
    db.Add(SeededInfo(1), DescriptorOf(1));
    db.Checkpoint();
  }
  DurableDatabaseOptions deeper = Options(dir.path(), "vocab-k16");
  deeper.database.K = 2 * kK;
  EXPECT_VPR_ERROR(DurableDatabase(deeper), "snapshot '" + dir.File("snapshot.vdb") + "'",
                   "holds descriptors of V=16 K=8 (vocabulary 'vocab-d1')",
                   "in use has V=16 K=16 (vocabulary 'vocab-k16')", "K differs", "another network layer or model");
  fs::remove(dir.File("snapshot.vdb"));
  EXPECT_VPR_ERROR(DurableDatabase(deeper), "journal '" + dir.File("journal.log") + "'", "K differs");
}

TEST(DurableDatabase, RefusesAJournalWhoseSnapshotIsMissing) {
  TempDir dir;
  {
    DurableDatabase db(Options(dir.path()));
    db.Add(SeededInfo(1), DescriptorOf(1));
    db.Checkpoint();
    db.Add(SeededInfo(2), DescriptorOf(2));
  }
  fs::remove(dir.File("snapshot.vdb"));
  EXPECT_VPR_ERROR(DurableDatabase(Options(dir.path())), "journal.log", "next id is 2", "loaded has 1");
}

TEST(DurableDatabase, ConcurrentAppendersAreAllDurableWithDistinctIds) {
  TempDir dir;
  constexpr int kThreads = 8, kEach = 25;
  std::vector<Enrolled> per_thread(kThreads);
  {
    DurableDatabase db(Options(dir.path()));
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t) {
      threads.emplace_back([&, t] {
        for (int i = 0; i < kEach; ++i) AddSeeded(db, 1000 + t * kEach + i, &per_thread[t]);
      });
    }
    for (std::thread& t : threads) t.join();
  }
  Enrolled all;
  for (const Enrolled& e : per_thread) all.insert(e.begin(), e.end());
  ASSERT_EQ(all.size(), static_cast<size_t>(kThreads * kEach));  // no id handed out twice
  EXPECT_EQ(all.begin()->first, 1u);
  EXPECT_EQ(all.rbegin()->first, static_cast<ReferenceId>(kThreads * kEach));
  DurableDatabase db(Options(dir.path()));
  ExpectExactly(db.database(), all);
}

// Adds racing with removals of their source: memory must hold what a replay of the journal rebuilds
// (changes reach memory in journal order), whichever way each race went.
TEST(DurableDatabase, MemoryIsWhatReplayRebuildsUnderRacingRemovals) {
  TempDir dir;
  std::vector<ReferenceId> served;
  std::map<ReferenceId, ReferenceInfo> served_info;
  {
    DurableDatabase db(Options(dir.path()));
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) {
      threads.emplace_back([&, t] {
        for (int i = 0; i < 15; ++i) db.Add(SeededInfo(3 * (t * 15 + i)), DescriptorOf(3 * (t * 15 + i)));  // robot-0
      });
    }
    threads.emplace_back([&] {
      for (int i = 0; i < 8; ++i) db.RemoveSource("robot-0");
    });
    for (std::thread& t : threads) t.join();
    served = db.database().Ids();
    for (ReferenceId id : served) db.database().GetInfo(id, &served_info[id]);
  }
  DurableDatabase db(Options(dir.path()));
  EXPECT_EQ(db.recovery().replay.adds, 60u);
  EXPECT_EQ(db.database().Ids(), served);
  for (ReferenceId id : served) {
    const uint64_t seed = static_cast<uint64_t>(served_info[id].frame + 5);  // SeededInfo: frame = seed - 5
    EXPECT_TRUE(SameReference(db.database(), id, SeededInfo(seed), DescriptorOf(seed)));
  }
}

TEST(DurableDatabase, AddAllJournalsABatchWithConsecutiveIdsInOrder) {
  TempDir dir;
  Enrolled enrolled;
  {
    DurableDatabase db(Options(dir.path()));
    AddSeeded(db, 100, &enrolled);  // id 1
    std::vector<ReferenceInfo> infos;
    std::vector<VladDescriptor> descriptors;
    for (uint64_t seed = 200; seed < 240; ++seed) {
      infos.push_back(SeededInfo(seed));
      descriptors.push_back(DescriptorOf(seed));
    }
    const std::vector<ReferenceId> ids = db.AddAll(infos, descriptors);
    ASSERT_EQ(ids.size(), 40u);
    for (size_t i = 0; i < ids.size(); ++i) {
      EXPECT_EQ(ids[i], 2 + i);
      enrolled[ids[i]] = 200 + i;
    }
    EXPECT_EQ(db.journal_records(), 41u);
    EXPECT_EQ(AddSeeded(db, 300, &enrolled), 42u);  // single adds go on after the batch
    EXPECT_TRUE(db.AddAll({}, {}).empty());
    ExpectExactly(db.database(), enrolled);
    // One invalid entry refuses the whole batch, naming it, before anything is journalled.
    const uint64_t bytes = db.journal_bytes();
    VladDescriptor unsorted = DescriptorOf(7);
    std::swap(unsorted.words.front(), unsorted.words.back());
    EXPECT_VPR_ERROR(db.AddAll({SeededInfo(5), SeededInfo(7)}, {DescriptorOf(5), unsorted}), "entry 1 of 2",
                     "invalid descriptor");
    EXPECT_VPR_ERROR(db.AddAll({SeededInfo(5)}, {}), "1 infos for 0 descriptors");
    EXPECT_EQ(db.journal_bytes(), bytes);
    EXPECT_EQ(db.database().size(), 42u);
  }
  DurableDatabase db(Options(dir.path()));
  EXPECT_EQ(db.recovery().replay.adds, 42u);
  ExpectExactly(db.database(), enrolled);
  EXPECT_EQ(db.database().next_id(), 43u);
}

TEST(DurableDatabase, BatchesAndSingleChangesFromManyThreadsAreAllDurable) {
  TempDir dir;
  constexpr int kThreads = 6, kBatches = 6, kBatch = 5;
  std::vector<Enrolled> per_thread(kThreads);
  {
    DurableDatabase db(Options(dir.path()));
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t) {
      threads.emplace_back([&, t] {
        for (int b = 0; b < kBatches; ++b) {
          const uint64_t first = 5000 + static_cast<uint64_t>((t * kBatches + b) * kBatch);
          if (t % 2 == 0) {  // singles
            for (int i = 0; i < kBatch; ++i) AddSeeded(db, first + i, &per_thread[t]);
            continue;
          }
          std::vector<ReferenceInfo> infos;
          std::vector<VladDescriptor> descriptors;
          for (int i = 0; i < kBatch; ++i) {
            infos.push_back(SeededInfo(first + i));
            descriptors.push_back(DescriptorOf(first + i));
          }
          const std::vector<ReferenceId> ids = db.AddAll(infos, descriptors);
          for (int i = 0; i < kBatch; ++i) {
            EXPECT_EQ(ids[i], ids[0] + i);  // a batch's ids are consecutive even under contention
            per_thread[t][ids[i]] = first + i;
          }
        }
      });
    }
    for (std::thread& t : threads) t.join();
  }
  Enrolled all;
  for (const Enrolled& e : per_thread) all.insert(e.begin(), e.end());
  ASSERT_EQ(all.size(), static_cast<size_t>(kThreads * kBatches * kBatch));
  EXPECT_EQ(all.rbegin()->first, all.size());
  DurableDatabase db(Options(dir.path()));
  ExpectExactly(db.database(), all);
}

// The snapshot holds values as f32; the precision is the opener's: a half database checkpointed and
// reopened half holds exactly the rounded values, in half the memory of the same file opened float.
TEST(DurableDatabase, HalfPrecisionIsKeptAcrossCheckpointAndReopen) {
  TempDir dir;
  DurableDatabaseOptions half = Options(dir.path());
  half.database.K = 384;  // rows big enough for the storage to dominate memory
  std::vector<VladDescriptor> rounded;
  {
    DurableDatabase db(half);
    for (uint64_t seed = 0; seed < 40; ++seed) {
      VladDescriptor d = SeededDescriptor(seed, kV, 384, 3);
      db.Add(SeededInfo(seed), d);  // half: not yet
    }
  }
  half.database.half_precision = true;
  size_t half_bytes = 0;
  {
    DurableDatabase db(half);  // journal replayed into a half store
    for (ReferenceId id = 1; id <= 40; ++id) {
      VladDescriptor d;
      ASSERT_TRUE(db.database().GetDescriptor(id, &d));
      const VladDescriptor original = SeededDescriptor(id - 1, kV, 384, 3);
      for (size_t i = 0; i < d.values.size(); ++i)
        ASSERT_EQ(d.values[i], HalfToFloatScalar(FloatToHalfScalar(original.values[i]))) << "id " << id;
      rounded.push_back(d);
    }
    db.Checkpoint();
    half_bytes = dynamic_cast<const InvertedWordStore&>(db.database()).memory_bytes();
  }
  {
    DurableDatabase reopened(half);  // from the snapshot
    EXPECT_TRUE(reopened.recovery().snapshot_loaded);
    EXPECT_EQ(dynamic_cast<const InvertedWordStore&>(reopened.database()).memory_bytes(), half_bytes);
    for (ReferenceId id = 1; id <= 40; ++id) {
      VladDescriptor d;
      ASSERT_TRUE(reopened.database().GetDescriptor(id, &d));
      EXPECT_EQ(d.values, rounded[id - 1].values) << "id " << id;
    }
  }
  DurableDatabaseOptions as_float = half;
  as_float.database.half_precision = false;
  DurableDatabase float_db(as_float);
  EXPECT_GT(dynamic_cast<const InvertedWordStore&>(float_db.database()).memory_bytes(), 3 * half_bytes / 2);
}

TEST(DurableDatabase, InvalidChangesAreRefusedBeforeTheJournal) {
  TempDir dir;
  DurableDatabase db(Options(dir.path()));
  const uint64_t bytes = db.journal_bytes();
  EXPECT_VPR_ERROR(db.Add(SeededInfo(1), SeededDescriptor(1, kV + 1, kK, 2)), "shape V=17 K=8", "holds V=16 K=8");
  VladDescriptor unsorted = DescriptorOf(3);
  std::swap(unsorted.words.front(), unsorted.words.back());
  EXPECT_VPR_ERROR(db.Add(SeededInfo(3), unsorted), "invalid descriptor");
  ReferenceInfo long_source = SeededInfo(1);
  long_source.source.assign(kMaxSourceLength + 1, 'x');
  EXPECT_VPR_ERROR(db.Add(long_source, DescriptorOf(1)), "source name of 4097 bytes");
  EXPECT_VPR_ERROR(db.RemoveSource(long_source.source), "source name of 4097 bytes");
  EXPECT_EQ(db.journal_bytes(), bytes);
  EXPECT_EQ(db.database().size(), 0u);
  EXPECT_EQ(db.Add(SeededInfo(1), DescriptorOf(1)), 1u);  // no id was spent on the refusals
}

TEST(DurableDatabase, FilesCanBeNamedInsteadOfAFolder) {
  TempDir dir;
  Enrolled enrolled;
  DurableDatabaseOptions o = Options("");
  o.snapshot_file = dir.File("refs.vdb");
  o.journal_file = dir.File("refs.vdb.journal");
  {
    DurableDatabase db(o);
    AddSeeded(db, 1, &enrolled);
    db.Checkpoint();
    AddSeeded(db, 2, &enrolled);
  }
  EXPECT_TRUE(fs::exists(dir.File("refs.vdb")));
  EXPECT_FALSE(fs::exists(dir.File("snapshot.vdb")));
  DurableDatabase db(o);
  EXPECT_EQ(db.recovery().snapshot_references, 1u);
  EXPECT_EQ(db.recovery().replay.adds, 1u);
  ExpectExactly(db.database(), enrolled);
  o.journal_file = dir.File("missing/refs.journal");
  EXPECT_VPR_ERROR(DurableDatabase(o), "folder '", "missing' of '", "does not exist");
}

TEST(DurableDatabaseOptions, CheckNamesTheField) {
  DurableDatabaseOptions o = Options("");
  EXPECT_VPR_ERROR(o.Check(), "a folder is required");
  o.snapshot_file = "/tmp/x.vdb";  // one file alone is not enough
  EXPECT_VPR_ERROR(o.Check(), "both a snapshot file and a journal file");
  o = Options("/tmp/x");
  o.max_syncs_in_flight = 0;
  EXPECT_VPR_ERROR(o.Check(), "max_syncs_in_flight");
  o = Options("/tmp/x", "");
  EXPECT_THROW(o.Check(), Error);
}

}  // namespace
}  // namespace vpr
