// DurableDatabase checkpoints (common/db/durable_database.h, docs/formats.md "Enrolment journal"):
// snapshot then fresh journal, a crash between any two steps losing nothing and applying nothing
// twice, a half-failed checkpoint, and the automatic policy.
#include "db/durable_database.h"

#include <gtest/gtest.h>

#include <condition_variable>
#include <filesystem>
#include <future>
#include <map>
#include <mutex>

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
  ASSERT_EQ(crash.at.size(), 4u);  // and before the new journal is created (kJournalStarting)
  // After the rotation: the old snapshot (next id 7), journal.log.prev (base 7) and an empty journal
  // (base 11): both journals replayed, the older first.
  for (int open = 0; open < 2; ++open) {  // and again: the previous journal stays until a checkpoint
    DurableDatabase db(Options(crash.at[CheckpointStep::kJournalRotated]));
    EXPECT_TRUE(db.recovery().previous_journal_found);
    EXPECT_FALSE(db.recovery().previous.stale);
    EXPECT_EQ(db.recovery().previous.records, 5u);  // 3 adds, a source removal, 1 add
    EXPECT_EQ(db.recovery().replay.records, 0u);
    ExpectExactly(db.database(), enrolled);
    EXPECT_EQ(db.database().next_id(), 11u);
  }
  // After the snapshot: the new one (next id 11) makes journal.log.prev (base 7) stale: removed.
  {
    DurableDatabase db(Options(crash.at[CheckpointStep::kSnapshotWritten]));
    EXPECT_TRUE(db.recovery().previous_journal_found);
    EXPECT_TRUE(db.recovery().previous.stale);
    EXPECT_EQ(db.recovery().previous.adds, 0u);
    ASSERT_EQ(db.recovery().messages.size(), 1u);
    EXPECT_TRUE(Contains(db.recovery().messages[0], "already in snapshot")) << db.recovery().messages[0];
    ExpectExactly(db.database(), enrolled);
    EXPECT_FALSE(fs::exists(db.previous_journal_path()));
  }
  {
    DurableDatabase db(Options(crash.at[CheckpointStep::kSnapshotWritten]));
    EXPECT_FALSE(db.recovery().previous_journal_found);
    EXPECT_EQ(db.recovery().replay.records, 0u);
    ExpectExactly(db.database(), enrolled);
  }
  // Complete, and the folder itself: the new snapshot and an empty journal.
  for (const std::string& folder : {crash.at[CheckpointStep::kPreviousJournalRemoved], dir}) {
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
  // journal.log.prev has the snapshot's next id as its base (no ADD), so it is not stale: replayed,
  // removing nothing the new snapshot still holds.
  DurableDatabase db(Options(crash.at[CheckpointStep::kSnapshotWritten]));
  EXPECT_FALSE(db.recovery().previous.stale);
  EXPECT_EQ(db.recovery().previous.records, 2u);
  EXPECT_EQ(db.recovery().previous.removals + db.recovery().previous.source_removals, 0u);
  EXPECT_EQ(db.recovery().replay.records, 0u);
  ExpectExactly(db.database(), enrolled);
}

// Changes go on while a checkpoint writes its snapshot: added from inside the step seam (after the
// rotation, before the snapshot), they land in the new journal, and every crash state has them.
TEST(DurableDatabase, ChangesGoOnWhileTheSnapshotIsWritten) {
  TempDir root;
  const std::string dir = root.File("db");
  Enrolled enrolled;
  CrashCopies crash{dir, {}, root.File("crash")};
  DurableDatabaseOptions o = Options(dir);
  DurableDatabase* live = nullptr;
  Enrolled before_rotation;
  o.on_checkpoint_step = [&](CheckpointStep step) {
    if (step == CheckpointStep::kJournalStarting) before_rotation = enrolled;
    if (step == CheckpointStep::kJournalRotated) {
      for (uint64_t seed = 50; seed < 53; ++seed) AddSeeded(*live, seed, &enrolled);  // would deadlock if held back
      EXPECT_TRUE(live->Remove(2));
      enrolled.erase(2);
    }
    crash(step);
  };
  {
    DurableDatabase db(o);
    live = &db;
    for (uint64_t seed = 0; seed < 5; ++seed) AddSeeded(db, seed, &enrolled);
    db.Checkpoint();
    EXPECT_EQ(db.journal_records(), 4u);  // the changes made during the checkpoint, in the new journal
  }
  ASSERT_EQ(crash.at.size(), 4u);  // and before the new journal is created (kJournalStarting)
  for (const auto& [step, folder] : crash.at) {
    DurableDatabase db(Options(folder));
    // Before the new journal exists the changes made during the checkpoint have not happened yet.
    ExpectExactly(db.database(), step == CheckpointStep::kJournalStarting ? before_rotation : enrolled);
  }
  DurableDatabase db(Options(dir));
  EXPECT_EQ(db.recovery().snapshot_references, 5u);  // the view taken before the rotation
  EXPECT_EQ(db.recovery().replay.records, 4u);
  ExpectExactly(db.database(), enrolled);
}

// A snapshot write that fails after the rotation leaves changes flowing into the new journal and
// journal.log.prev on disk; the next checkpoint covers both (holding changes back) and removes it.
TEST(DurableDatabase, AFailedSnapshotIsCoveredByTheNextCheckpoint) {
  TempDir root;
  const std::string dir = root.File("db");
  Enrolled enrolled;
  DurableDatabaseOptions o = Options(dir);
  int fail = 1;
  o.on_checkpoint_step = [&](CheckpointStep step) {
    if (step == CheckpointStep::kJournalRotated && fail-- > 0) throw Error("injected: disk full");
  };
  auto db = std::make_unique<DurableDatabase>(o);
  for (uint64_t seed = 0; seed < 3; ++seed) AddSeeded(*db, seed, &enrolled);
  EXPECT_VPR_ERROR(db->Checkpoint(), "injected");
  EXPECT_EQ(AddSeeded(*db, 3, &enrolled), 4u);  // not refused
  EXPECT_TRUE(fs::exists(db->previous_journal_path()));
  EXPECT_FALSE(fs::exists(db->snapshot_path()));
  {
    const std::string copy = root.File("crash");
    fs::copy(dir, copy, fs::copy_options::recursive);  // a crash now
    DurableDatabase reopened(Options(copy));
    EXPECT_EQ(reopened.recovery().previous.records, 3u);
    EXPECT_EQ(reopened.recovery().replay.records, 1u);
    ExpectExactly(reopened.database(), enrolled);
  }
  db->Checkpoint();
  EXPECT_FALSE(fs::exists(db->previous_journal_path()));
  EXPECT_EQ(db->journal_records(), 0u);
  EXPECT_EQ(AddSeeded(*db, 4, &enrolled), 5u);
  db.reset();  // closed (and unlocked) before it is opened again
  DurableDatabase reopened(Options(dir));
  EXPECT_FALSE(reopened.recovery().previous_journal_found);
  EXPECT_EQ(reopened.recovery().snapshot_references, 4u);
  ExpectExactly(reopened.database(), enrolled);
}

// A blocking checkpoint (one with journal.log.prev to cover) that stops between its snapshot and its
// new journal refuses changes while the journal cannot be started; each change tries again, so once
// there is space changes go on, with no id spent by the refused ones.
TEST(DurableDatabase, HalfFailedCheckpointRefusesChangesUntilTheJournalCanBeStarted) {
  TempDir dir;
  Enrolled enrolled;
  std::vector<std::string> logged;
  DurableDatabaseOptions o = Options(dir.path());
  o.log = [&](const std::string& line) { logged.push_back(line); };
  int rotations = 0;
  bool fail_blocking = true, disk_full = false;
  o.on_checkpoint_step = [&](CheckpointStep step) {
    if (step == CheckpointStep::kJournalRotated && rotations++ == 0) throw Error("injected: first snapshot fails");
    if (step == CheckpointStep::kSnapshotWritten && rotations == 1 && fail_blocking) {
      fail_blocking = false;
      disk_full = true;
      throw Error("injected: disk gone");
    }
    if (step == CheckpointStep::kJournalStarting && disk_full) throw Error("injected: disk still full");
  };
  {
    DurableDatabase db(o);
    for (uint64_t seed = 0; seed < 3; ++seed) AddSeeded(db, seed, &enrolled);
    EXPECT_VPR_ERROR(db.Checkpoint(), "first snapshot fails");  // leaves journal.log.prev
    EXPECT_EQ(AddSeeded(db, 3, &enrolled), 4u);                 // into the new journal
    EXPECT_VPR_ERROR(db.Checkpoint(), "disk gone");             // blocking: snapshot written, no journal
    EXPECT_TRUE(db.CheckpointDue());
    EXPECT_VPR_ERROR(db.Add(SeededInfo(4), DescriptorOf(4)), "could not start a new journal",
                     "refused until it can be started", "starting it again failed: injected: disk still full");
    EXPECT_VPR_ERROR(db.RemoveSource("robot-0"), "refused");
    disk_full = false;  // space again: the next change starts the journal
    EXPECT_EQ(AddSeeded(db, 4, &enrolled), 5u);
    EXPECT_EQ(AddSeeded(db, 5, &enrolled), 6u);
    EXPECT_TRUE(testing::Contains(logged.back(), "started journal '" + db.journal_path() + "'")) << logged.back();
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
    if (step == CheckpointStep::kPreviousJournalRemoved && !signalled) {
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

TEST(DurableDatabase, EveryCheckpointIsReportedWithItsTriggerAndResult) {
  TempDir dir;
  Enrolled enrolled;
  std::mutex mutex;
  std::condition_variable reported;
  std::vector<CheckpointReport> reports;
  DurableDatabaseOptions o = Options(dir.path());
  o.background_checkpoints = true;
  o.checkpoint_every_records = 3;
  o.on_checkpoint = [&](const CheckpointReport& r) {
    std::lock_guard<std::mutex> lock(mutex);
    reports.push_back(r);
    reported.notify_all();
  };
  bool fail = false;
  o.on_checkpoint_step = [&](CheckpointStep step) {
    if (fail && step == CheckpointStep::kJournalRotated) Fail("disk on fire");
  };
  DurableDatabase db(o);
  AddSeeded(db, 0, &enrolled);
  AddSeeded(db, 1, &enrolled);
  db.Checkpoint();
  {
    std::lock_guard<std::mutex> lock(mutex);
    ASSERT_EQ(reports.size(), 1u);
    const CheckpointReport& r = reports[0];
    EXPECT_EQ(r.trigger, CheckpointTrigger::kRequested);
    EXPECT_TRUE(r.ok);
    EXPECT_EQ(r.error, "");
    EXPECT_EQ(r.references, 2u);
    EXPECT_EQ(r.snapshot_bytes, fs::file_size(db.snapshot_path()));
    EXPECT_GT(r.seconds, 0);
    EXPECT_LE(r.held_seconds, r.seconds);
  }
  // The third record since that checkpoint makes the background one due.
  for (uint64_t seed = 2; seed < 5; ++seed) AddSeeded(db, seed, &enrolled);
  {
    std::unique_lock<std::mutex> lock(mutex);
    ASSERT_TRUE(reported.wait_for(lock, std::chrono::seconds(10), [&] { return reports.size() == 2; }));
    EXPECT_EQ(reports[1].trigger, CheckpointTrigger::kAutomatic);
    EXPECT_TRUE(reports[1].ok);
    EXPECT_EQ(reports[1].references, 5u);
  }
  fail = true;
  EXPECT_VPR_ERROR(db.Checkpoint(), "disk on fire");
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_EQ(reports.size(), 3u);
  EXPECT_FALSE(reports[2].ok);
  EXPECT_EQ(reports[2].trigger, CheckpointTrigger::kRequested);
  EXPECT_NE(reports[2].error.find("disk on fire"), std::string::npos) << reports[2].error;
  EXPECT_STREQ(ToString(CheckpointTrigger::kFormatUpgrade), "format_upgrade");
}

}  // namespace
}  // namespace vpr
