// A full disk under the crash-safe database (common/db/durable_database.h): a change the journal
// cannot store is refused with nothing of it kept and no id spent, and changes succeed again as
// soon as there is space, without a checkpoint or a restart. Through an injected writer failure, and
// on a real tmpfs that fills up (where the test may mount one).
#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <filesystem>

#include "db/durable_database.h"
#include "db/durable_test_support.h"
#include "testing/small_filesystem.h"
#include "testing/test_support.h"

namespace vpr {
namespace {

using testing::AddSeeded;
using testing::DescriptorOf;
using testing::Enrolled;
using testing::ExpectExactly;
using testing::Options;
using testing::SeededInfo;
using testing::TempDir;

// write(2) fails with ENOSPC while `full` is set.
JournalSystemCalls FullWhen(std::atomic<bool>& full) {
  JournalSystemCalls real = JournalSystemCalls::Real(), calls = real;
  calls.write = [&full, real](int fd, const void* data, size_t size) -> ssize_t {
    if (full) {
      errno = ENOSPC;
      return -1;
    }
    return real.write(fd, data, size);
  };
  return calls;
}

TEST(DurableDatabaseFullDisk, RefusedChangesKeepNothingSpendNoIdAndLaterOnesSucceed) {
  TempDir dir;
  Enrolled enrolled;
  std::atomic<bool> full{false};
  DurableDatabaseOptions o = Options(dir.path());
  o.journal_calls = FullWhen(full);
  {
    DurableDatabase db(o);
    EXPECT_EQ(AddSeeded(db, 0, &enrolled), 1u);
    EXPECT_EQ(AddSeeded(db, 1, &enrolled), 2u);
    full = true;
    EXPECT_THROW(db.Add(SeededInfo(2), DescriptorOf(2)), JournalRefused);
    EXPECT_VPR_ERROR(db.AddAll({SeededInfo(3), SeededInfo(4)}, {DescriptorOf(3), DescriptorOf(4)}),
                     "No space left on device", "not stored");
    EXPECT_VPR_ERROR(db.Remove(1), "No space left on device");
    EXPECT_VPR_ERROR(db.RemoveSource(SeededInfo(0).source), "No space left on device");
    ExpectExactly(db.database(), enrolled);  // nothing applied in memory
    full = false;
    // The refused changes took no id: the next one gets 3, a batch 4 and 5.
    EXPECT_EQ(AddSeeded(db, 2, &enrolled), 3u);
    const std::vector<ReferenceId> ids = db.AddAll({SeededInfo(3), SeededInfo(4)}, {DescriptorOf(3), DescriptorOf(4)});
    EXPECT_EQ(ids, (std::vector<ReferenceId>{4, 5}));
    enrolled[4] = 3;
    enrolled[5] = 4;
    EXPECT_TRUE(db.Remove(2));
    enrolled.erase(2);
    ExpectExactly(db.database(), enrolled);
  }
  DurableDatabase db(Options(dir.path()));
  ExpectExactly(db.database(), enrolled);
  EXPECT_EQ(db.database().next_id(), 6u);
}

// The same on a real filesystem of 1 MiB: enrol until the disk is full, free it, enrol again.
TEST(DurableDatabaseFullDisk, ARealFullDiskAndSpaceAgain) {
  TempDir dir;
  testing::SmallFilesystem disk(dir.File("disk"), 1 << 20);
  if (!disk.available()) GTEST_SKIP() << "no small filesystem to fill: " << disk.why();
  Enrolled enrolled;
  DurableDatabaseOptions o = Options(dir.File("disk/db"));
  o.checkpoint_every_records = 0;
  o.checkpoint_every_bytes = 0;
  {
    DurableDatabase db(o);
    for (uint64_t seed = 0; seed < 5; ++seed) AddSeeded(db, seed, &enrolled);
    disk.Fill();
    // The journal's last page may still take a few records (a smaller one even after a refusal): each
    // change is either stored or refused with nothing of it kept.
    uint64_t seed = 5;
    int refused = 0;
    for (; refused < 3 && seed < 1000; ++seed) {
      try {
        AddSeeded(db, seed, &enrolled);
      } catch (const JournalRefused& e) {
        ++refused;
        EXPECT_TRUE(testing::Contains(e.what(), "No space left on device")) << e.what();
      }
    }
    ASSERT_EQ(refused, 3) << "the disk never filled";
    ExpectExactly(db.database(), enrolled);
    disk.Free();
    const ReferenceId next = enrolled.rbegin()->first + 1;  // the refused ones spent no id
    EXPECT_EQ(AddSeeded(db, seed, &enrolled), next);
    EXPECT_EQ(AddSeeded(db, seed + 1, &enrolled), next + 1);
  }
  DurableDatabase db(o);
  EXPECT_TRUE(db.recovery().replay.damages.empty());
  ExpectExactly(db.database(), enrolled);
}

}  // namespace
}  // namespace vpr
