// Loop-closure exclusion (SearchParams::recent): a query leaves out its own source's last M frames
// and the references younger than an age, counted back from the query's frame and stamp; other
// sources and the plain source filters are unaffected.
#include <gtest/gtest.h>

#include <limits>

#include "db/db_test_support.h"
#include "db/reference_database.h"
#include "testing/test_support.h"

namespace vpr {
namespace {

using testing::IdsOf;
using testing::TopK;

constexpr int64_t kSecond = 1000000000;

// Every reference is the same one-word, one-value descriptor, scaled by `score`: its score against
// the query {word 0: 1} is exactly `score`, so the expected order is known without the store.
VladDescriptor Scaled(float score) {
  VladDescriptor d;
  d.V = 2, d.K = 1, d.words = {0}, d.values = {score};
  return d;
}

class RecentExclusionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    DatabaseOptions options;
    options.vocabulary_id = "vocab-test";
    options.V = 2;
    options.K = 1;
    options.threads = 1;
    db_ = CreateDatabase(options);
    // Robot "r" enrolled frames 1..10, one per second (stamp = frame seconds); the newest scores
    // highest, as a robot's own last frame would. Robot "o" enrolled frames 1..3 at the same times.
    for (int f = 1; f <= 10; ++f) Add("r", f, static_cast<float>(f));
    for (int f = 1; f <= 3; ++f) Add("o", f, 0.5f + static_cast<float>(f));  // ids 11..13
  }

  void Add(const std::string& source, int64_t frame, float score) {
    ReferenceInfo info;
    info.source = source;
    info.frame = frame;
    info.stamp_ns = frame * kSecond;
    db_->Add(info, Scaled(score));
  }

  // Robot r queries with its frame 10, taken at 10 s.
  SearchParams Recent(int64_t last_frames, int64_t age_ns, int k = 4) {
    SearchParams p = TopK(k);
    p.recent.source = "r";
    p.recent.frame = 10;
    p.recent.stamp_ns = 10 * kSecond;
    p.recent.last_frames = last_frames;
    p.recent.age_ns = age_ns;
    return p;
  }

  std::vector<ReferenceId> Ids(const SearchParams& p) { return IdsOf(db_->Search(Scaled(1.f), p)); }

  std::unique_ptr<ReferenceDatabase> db_;
};

TEST_F(RecentExclusionTest, OffByDefault) {
  EXPECT_EQ(Ids(Recent(0, 0)), (std::vector<ReferenceId>{10, 9, 8, 7}));
}

TEST_F(RecentExclusionTest, LastFramesLeavesOutTheSourcesNewestFrames) {
  // M = 1: frame 10 itself; M = 3: frames 8, 9, 10. The next best are then r's 7, 6, ... and o's.
  EXPECT_EQ(Ids(Recent(1, 0)), (std::vector<ReferenceId>{9, 8, 7, 6}));
  EXPECT_EQ(Ids(Recent(3, 0)), (std::vector<ReferenceId>{7, 6, 5, 4}));
  // M = 7 leaves r's frames 1..3 (scores 1..3) and o's (1.5, 2.5, 3.5): o's 3.5 now comes first.
  EXPECT_EQ(Ids(Recent(7, 0)), (std::vector<ReferenceId>{13, 3, 12, 2}));
  // A window wider than the whole run leaves only the other robot.
  EXPECT_EQ(Ids(Recent(1000, 0)), (std::vector<ReferenceId>{13, 12, 11}));
}

TEST_F(RecentExclusionTest, AgeLeavesOutReferencesYoungerThanIt) {
  // Stamps are frame seconds; the query is at 10 s. Age 2.5 s: stamps above 7.5 s (frames 8..10).
  EXPECT_EQ(Ids(Recent(0, 2 * kSecond + kSecond / 2)), (std::vector<ReferenceId>{7, 6, 5, 4}));
  // Age exactly 2 s: above 8 s, so frame 8 (at 8 s, not younger than 2 s) stays.
  EXPECT_EQ(Ids(Recent(0, 2 * kSecond)), (std::vector<ReferenceId>{8, 7, 6, 5}));
}

TEST_F(RecentExclusionTest, BothLimitsTogetherLeaveOutTheUnion) {
  // Last 2 frames (9, 10) or younger than 4.5 s (6..10): 6..10 are out.
  EXPECT_EQ(Ids(Recent(2, 4 * kSecond + kSecond / 2)), (std::vector<ReferenceId>{5, 4, 13, 3}));
}

TEST_F(RecentExclusionTest, OtherSourcesAndFiltersAreUnaffected) {
  // Robot o querying with the same window excludes nothing of r.
  SearchParams p = Recent(1000, 0);
  p.recent.source = "o";
  EXPECT_EQ(Ids(p), (std::vector<ReferenceId>{10, 9, 8, 7}));
  // A source never enrolled: nothing is excluded.
  p.recent.source = "nobody";
  EXPECT_EQ(Ids(p), (std::vector<ReferenceId>{10, 9, 8, 7}));
  // Together with an include filter: only r, minus its last 5 frames.
  SearchParams q = Recent(5, 0, 10);
  q.include_sources = {"r"};
  EXPECT_EQ(Ids(q), (std::vector<ReferenceId>{5, 4, 3, 2, 1}));
}

TEST_F(RecentExclusionTest, WindowsReachingPastTheFirstFrameDoNotOverflow) {
  SearchParams p = Recent(std::numeric_limits<int64_t>::max(), std::numeric_limits<int64_t>::max());
  p.recent.frame = std::numeric_limits<int64_t>::min() + 1;
  p.recent.stamp_ns = -5;
  EXPECT_EQ(Ids(p), (std::vector<ReferenceId>{13, 12, 11}));
}

TEST_F(RecentExclusionTest, InvalidParametersAreRefused) {
  EXPECT_VPR_ERROR(db_->Search(Scaled(1.f), Recent(-1, 0)), "recent-frames exclusion must be >= 0");
  EXPECT_VPR_ERROR(db_->Search(Scaled(1.f), Recent(0, -1)), "recent-age exclusion must be >= 0");
  SearchParams p = Recent(3, 0);
  p.recent.source.clear();
  EXPECT_VPR_ERROR(db_->Search(Scaled(1.f), p), "needs the query's source");
  EXPECT_EQ(db_->size(), 13u);
}

}  // namespace
}  // namespace vpr
