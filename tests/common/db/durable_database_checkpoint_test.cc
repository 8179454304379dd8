// DurableDatabase checkpoints (common/db/durable_database.h, docs/formats.md "Enrolment journal"):
// snapshot then fresh journal, a crash between any two steps losing nothing and applying nothing
// twice, a half-failed checkpoint, and the automatic policy.
#include "db/durable_database.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <future>
#include <map>

#include "db/durable_test_support.h"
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
using testing::SeededInfo;
using testing::TempDir;

TEST(DurableDatabase, CheckpointThenMoreChangesThenReopen) {
  TempDir dir;
  Enrolled enrolled;
  {
    DurableDatabase db(Options(dir.path()));
    for (uint64_t seed = 0; seed < 6; ++seed) AddSeeded(db, seed, &enrolled);
    db.Checkpoint();
    EXPECT_EQ(db.journal_records(), 0u);
    EXPECT_TRUE(fs::exists(db.snapshot_path()));
    EXPECT_FALSE(fs::exists(db.snapshot_path() + ".tmp"));
    EXPECT_FALSE(fs::exists(db.journal_path() + ".tmp"));
    for (uint64_t seed = 6; seed < 10; ++seed) AddSeeded(db, seed, &enrolled);
    EXPECT_TRUE(db.Remove(1));
    enrolled.erase(1);
  }
  DurableDatabase db(Options(dir.path()));
  EXPECT_TRUE(db.recovery().snapshot_loaded);
  EXPECT_EQ(db.recovery().snapshot_references, 6u);
  EXPECT_EQ(db.recovery().replay.header.base_next_id, 7u);
  EXPECT_EQ(db.recovery().replay.adds, 4u);
  EXPECT_EQ(db.recovery().replay.removals, 1u);
  ExpectExactly(db.database(), enrolled);
}

// Copies the folder as it is at each checkpoint step: the state a crash right there would leave.
struct CrashCopies {
  std::string from;
  std::map<CheckpointStep, std::string> at;
  std::string base;
  void operator()(CheckpointStep step) {
    const std::string to = base + "_" + std::to_string(static_cast<int>(step));
    fs::remove_all(to);
    fs::copy(from, to, fs::copy_options::recursive);
    at[step] = to;
  }
};

TEST(DurableDatabase, ACrashBetweenCheckpointStepsLosesNothingAndAppliesNothingTwice) {
  TempDir root;
  const std::string dir = root.File("db");
  Enrolled enrolled;
  CrashCopies crash{dir, {}, root.File("crash")};
  DurableDatabaseOptions o = Options(dir);
  o.on_checkpoint_step = [&](CheckpointStep step) { crash(step); };
  {
    DurableDatabase db(o);
    for (uint64_t seed = 0; seed < 6; ++seed) AddSeeded(db, seed, &enrolled);
    db.Checkpoint();  // first snapshot
    for (uint64_t seed = 6; seed < 9; ++seed) AddSeeded(db, seed, &enrolled);
    EXPECT_EQ(db.RemoveSource("robot-0"), 3u);  // seeds 0, 3, 6 = ids 1, 4, 7
    for (ReferenceId id : {1, 4, 7}) enrolled.erase(id);
    AddSeeded(db, 9, &enrolled);  // robot-0 again, after the removal: must survive every replay
    crash.at.clear();
    db.Checkpoint();
  }
  ASSERT_EQ(crash.at.size(), 2u);
  // After step 1: new snapshot + the old journal (base 7 < next id 11): discarded as stale.
  {
    DurableDatabase db(Options(crash.at[CheckpointStep::kSnapshotWritten]));
    EXPECT_TRUE(db.recovery().replay.stale);
    EXPECT_EQ(db.recovery().replay.adds, 0u);
    ASSERT_EQ(db.recovery().messages.size(), 1u);
    EXPECT_TRUE(Contains(db.recovery().messages[0], "checkpoint was interrupted")) << db.recovery().messages[0];
    ExpectExactly(db.database(), enrolled);
  }
  // Reopened, the stale journal was replaced: a second open replays nothing and still has it all.
  {
    DurableDatabase db(Options(crash.at[CheckpointStep::kSnapshotWritten]));
    EXPECT_FALSE(db.recovery().replay.stale);
    EXPECT_EQ(db.recovery().replay.records, 0u);
    ExpectExactly(db.database(), enrolled);
  }
  // After step 2, and the folder itself: the new snapshot and an empty journal.
  for (const std::string& folder : {crash.at[CheckpointStep::kJournalReplaced], dir}) {
    DurableDatabase db(Options(folder));
    EXPECT_EQ(db.recovery().replay.records, 0u);
    ExpectExactly(db.database(), enrolled);
  }
  // A crash inside the snapshot write (before its rename) leaves a partial .tmp: ignored and removed.
  const std::string leftover = (fs::path(dir) / "snapshot.vdb.tmp").string();
  testing::WriteBytes(leftover, {1, 2, 3}, 3);
  DurableDatabase db(Options(dir));
  EXPECT_FALSE(fs::exists(leftover));
  ExpectExactly(db.database(), enrolled);
}

// Only removals since the last checkpoint: the snapshot's next id equals the journal's base, so a
// crash after step 1 replays the removals over a snapshot that already reflects them.
TEST(DurableDatabase, ACrashAfterARemovalOnlyCheckpointReplaysThemHarmlessly) {
  TempDir root;
  const std::string dir = root.File("db");
  Enrolled enrolled;
  CrashCopies crash{dir, {}, root.File("crash")};
  DurableDatabaseOptions o = Options(dir);
  {
    DurableDatabase db(o);
    for (uint64_t seed = 0; seed < 6; ++seed) AddSeeded(db, seed, &enrolled);
    db.Checkpoint();
  }
  o.on_checkpoint_step = [&](CheckpointStep step) { crash(step); };
  {
    DurableDatabase db(o);
    EXPECT_TRUE(db.Remove(2));
    EXPECT_EQ(db.RemoveSource("robot-0"), 2u);  // ids 1, 4
    for (ReferenceId id : {1, 2, 4}) enrolled.erase(id);
    db.Checkpoint();
  }
  DurableDatabase db(Options(crash.at[CheckpointStep::kSnapshotWritten]));
  EXPECT_FALSE(db.recovery().replay.stale);
  EXPECT_EQ(db.recovery().replay.records, 2u);
  EXPECT_EQ(db.recovery().replay.removals + db.recovery().replay.source_removals, 0u);
  ExpectExactly(db.database(), enrolled);
}

TEST(DurableDatabase, HalfFailedCheckpointRefusesChangesUntilOneSucceeds) {
  TempDir dir;
  Enrolled enrolled;
  DurableDatabaseOptions o = Options(dir.path());
  bool fail_once = true;
  o.on_checkpoint_step = [&](CheckpointStep step) {
    if (step == CheckpointStep::kSnapshotWritten && fail_once) {
      fail_once = false;
      throw Error("injected: disk gone");
    }
  };
  {
    DurableDatabase db(o);
    for (uint64_t seed = 0; seed < 3; ++seed) AddSeeded(db, seed, &enrolled);
    EXPECT_VPR_ERROR(db.Checkpoint(), "injected");
    EXPECT_TRUE(db.CheckpointDue());
    EXPECT_VPR_ERROR(db.Add(SeededInfo(3), DescriptorOf(3)), "refused until a checkpoint succeeds");
    EXPECT_VPR_ERROR(db.RemoveSource("robot-0"), "refused");
    db.Checkpoint();
    EXPECT_EQ(AddSeeded(db, 3, &enrolled), 4u);
  }
  DurableDatabase db(Options(dir.path()));
  ExpectExactly(db.database(), enrolled);
}

TEST(DurableDatabase, CheckpointIsDueAfterTheConfiguredRecordsOrBytes) {
  TempDir root;
  DurableDatabaseOptions o = Options(root.File("by_records"));
  o.checkpoint_every_records = 4;
  o.checkpoint_every_bytes = 0;
  {
    DurableDatabase db(o);
    for (uint64_t seed = 0; seed < 3; ++seed) db.Add(SeededInfo(seed), DescriptorOf(seed));
    EXPECT_FALSE(db.CheckpointDue());
    db.Add(SeededInfo(3), DescriptorOf(3));
    EXPECT_TRUE(db.CheckpointDue());
    db.Checkpoint();
    EXPECT_FALSE(db.CheckpointDue());
  }
  o = Options(root.File("by_bytes"));
  o.checkpoint_every_records = 0;
  o.checkpoint_every_bytes = 200;
  DurableDatabase db(o);
  EXPECT_LT(db.journal_bytes(), 200u);  // the header alone
  EXPECT_FALSE(db.CheckpointDue());
  db.Add(SeededInfo(4), DescriptorOf(4));  // 5 words x 8 floats: 160 bytes of values alone
  EXPECT_GE(db.journal_bytes(), 200u);
  EXPECT_TRUE(db.CheckpointDue());
}

TEST(DurableDatabase, BackgroundCheckpointRunsOnceDue) {
  TempDir dir;
  Enrolled enrolled;
  std::promise<void> replaced;
  DurableDatabaseOptions o = Options(dir.path());
  o.background_checkpoints = true;
  o.checkpoint_every_records = 3;
  bool signalled = false;
  o.on_checkpoint_step = [&](CheckpointStep step) {
    if (step == CheckpointStep::kJournalReplaced && !signalled) {
      signalled = true;
      replaced.set_value();
    }
  };
  {
    DurableDatabase db(o);
    for (uint64_t seed = 0; seed < 3; ++seed) AddSeeded(db, seed, &enrolled);
    ASSERT_EQ(replaced.get_future().wait_for(std::chrono::seconds(10)), std::future_status::ready);
    EXPECT_EQ(db.last_checkpoint_error(), "");
  }
  EXPECT_TRUE(fs::exists(dir.File("snapshot.vdb")));
  DurableDatabase db(Options(dir.path()));
  EXPECT_EQ(db.recovery().snapshot_references, 3u);
  ExpectExactly(db.database(), enrolled);
}

}  // namespace
}  // namespace vpr
