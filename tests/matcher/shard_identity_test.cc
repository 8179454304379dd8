// The partition rule and the global reference ids, checked against a bit-by-bit CRC-32 written in
// the test (tests/matcher/matcher_test_support.h), and the shard record kept beside a database file.
#include "shard_identity.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "io/byte_io.h"
#include "matcher_test_support.h"
#include "shard_record.h"
#include "testing/test_support.h"

namespace vpr::matcher {
namespace {

using matcher_testing::BitwiseCrc32;
using matcher_testing::ExpectedShard;
using matcher_testing::RandomDescriptor;

TEST(ShardRule, TheTestsCrcIsTheStandardOne) {
  EXPECT_EQ(BitwiseCrc32("123456789"), 0xCBF43926u);  // the CRC-32 check value
  EXPECT_EQ(BitwiseCrc32(""), 0u);
}

TEST(ShardRule, OwnerIsCrcOfSourceNewlineFrameModuloTheShardCount) {
  for (uint32_t n : {1u, 2u, 3u, 7u})
    for (const char* source : {"cam", "night_right", "", "robot-4/front"})
      for (int64_t frame : {int64_t{0}, int64_t{1}, int64_t{12}, int64_t{-3}, int64_t{1} << 40})
        EXPECT_EQ(OwnerShard(source, frame, n), ExpectedShard(source, frame, n)) << source << " " << frame << " " << n;
  // Source and frame are separated: ("a1", 2) and ("a", 12) are different keys.
  EXPECT_EQ(OwnerShard("a1", 2, 1000), BitwiseCrc32("a1\n2") % 1000);
  EXPECT_EQ(OwnerShard("a", 12, 1000), BitwiseCrc32("a\n12") % 1000);
}

TEST(ShardRule, SpreadsAFramesSequenceEvenly) {
  std::vector<int> per_shard(3, 0);
  for (int frame = 0; frame < 3000; ++frame) ++per_shard[OwnerShard("day_left", frame, 3)];
  for (int n : per_shard) {
    EXPECT_GT(n, 850);  // 1000 expected; a binomial(3000, 1/3) is within +-150 with overwhelming odds
    EXPECT_LT(n, 1150);
  }
}

TEST(ShardIdentity, GlobalIdsAreUniqueAcrossShardsAndUnchangedUnsharded) {
  EXPECT_EQ(ShardIdentity{}.GlobalId(1), 1u);
  EXPECT_EQ(ShardIdentity{}.GlobalId(77), 77u);
  std::set<ReferenceId> ids;
  for (uint32_t index = 0; index < 3; ++index) {
    const ShardIdentity s{index, 3};
    for (ReferenceId local = 1; local <= 100; ++local) {
      const ReferenceId global = s.GlobalId(local);
      EXPECT_EQ(global % 3, index);
      EXPECT_EQ(global / 3, local);
      EXPECT_TRUE(ids.insert(global).second) << global;
    }
  }
  EXPECT_EQ((ShardIdentity{2, 3}.GlobalId(5)), 17u);  // 5 * 3 + 2
}

TEST(ShardIdentity, ChecksItsFlags) {
  EXPECT_VPR_ERROR((ShardIdentity{3, 3}.Check()), "--shard-index must be in [0, --shards) = [0, 3), got 3");
  EXPECT_VPR_ERROR((ShardIdentity{0, 0}.Check()), "--shards must be in [1, 1024], got 0");
  EXPECT_NO_THROW((ShardIdentity{2, 3}.Check()));
  EXPECT_EQ((ShardIdentity{1, 3}.Describe()), "shard 1 of 3");
}

class ShardRecordTest : public ::testing::Test {
 protected:
  std::string db() const { return dir_.File("refs.vprdb"); }
  // A database of `n` references whose (source "cam", frame) are owned by `shard`.
  std::unique_ptr<ReferenceDatabase> OwnedBy(const ShardIdentity& shard, int n) {
    auto d = CreateDatabase({"1234abcd", 16, 4, 1});
    std::mt19937 rng(9);
    for (int frame = 0, added = 0; added < n; ++frame) {
      if (ExpectedShard("cam", frame, shard.count) != shard.index) continue;
      ReferenceInfo info;
      info.source = "cam";
      info.frame = frame;
      d->Add(info, RandomDescriptor(16, 4, 3, rng));
      ++added;
    }
    return d;
  }
  vpr::testing::TempDir dir_;
};

TEST_F(ShardRecordTest, RoundTripsAndAcceptsItsOwnShard) {
  EXPECT_FALSE(ReadShardRecord(db()).has_value());
  WriteShardRecord(db(), {1, 3});
  EXPECT_EQ(ShardRecordPath(db()), db() + ".shard");
  const std::optional<ShardIdentity> r = ReadShardRecord(db());
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->index, 1u);
  EXPECT_EQ(r->count, 3u);
  EXPECT_NO_THROW(CheckSnapshotShard(db(), {1, 3}, *OwnedBy({1, 3}, 10)));
}

TEST_F(ShardRecordTest, RefusesAnotherShardsSnapshot) {
  WriteShardRecord(db(), {0, 3});
  const auto refs = OwnedBy({0, 3}, 5);
  EXPECT_VPR_ERROR(CheckSnapshotShard(db(), {1, 3}, *refs), "was saved by shard 0 of 3", "this matcher is shard 1 of 3",
                   "--shards 3 --shard-index 0");
  EXPECT_VPR_ERROR(CheckSnapshotShard(db(), {0, 2}, *refs), "was saved by shard 0 of 3");
  EXPECT_VPR_ERROR(CheckSnapshotShard(db(), {0, 1}, *refs), "was saved by shard 0 of 3", "this matcher is shard 0 of 1");
}

TEST_F(ShardRecordTest, AnUnshardedSnapshotServesOnlyUnsharded) {
  const auto refs = OwnedBy({0, 1}, 12);
  EXPECT_NO_THROW(CheckSnapshotShard(db(), {0, 1}, *refs));
  EXPECT_VPR_ERROR(CheckSnapshotShard(db(), {0, 3}, *refs), "has no shard record", "unsharded matcher");
}

TEST_F(ShardRecordTest, RefusesARecordThatDoesNotFitTheReferences) {
  WriteShardRecord(db(), {2, 3});
  // References of shard 0 under a record of shard 2 (a record copied beside the wrong file).
  const auto refs = OwnedBy({0, 3}, 4);
  EXPECT_VPR_ERROR(CheckSnapshotShard(db(), {2, 3}, *refs), "is recorded as shard 2 of 3 but its reference 1",
                   "belongs to shard 0");
}

TEST_F(ShardRecordTest, RefusesAMalformedRecord) {
  const std::string text = "shard_index 1\nshard_count\n";
  WriteFileAtomically(ShardRecordPath(db()), std::vector<uint8_t>(text.begin(), text.end()));
  EXPECT_VPR_ERROR(ReadShardRecord(db()), db() + ".shard", "malformed line 'shard_count'");
  const std::string bad = "shard_index 3\nshard_count 3\n";
  WriteFileAtomically(ShardRecordPath(db()), std::vector<uint8_t>(bad.begin(), bad.end()));
  EXPECT_VPR_ERROR(ReadShardRecord(db()), "shard 3 of 3 is not a valid shard");
}

}  // namespace
}  // namespace vpr::matcher
