// ReferenceDatabase::SearchAndScoreAll (common/db/inverted_word_store_search.cc, db/source_scores.h):
// every eligible reference's score grouped by source and indexed by frame, hand-checked on one-value
// descriptors whose scores are known without the store, and bit-identical to Search's floats on
// random Region-VLAD-shaped descriptors, with one and several threads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <random>

#include "db/db_test_support.h"
#include "db/reference_database.h"
#include "testing/test_support.h"

namespace vpr {
namespace {

using testing::IdsOf;
using testing::RandomDescriptor;
using testing::TopK;

std::unique_ptr<ReferenceDatabase> NewDatabase(int V, int K, int threads) {
  DatabaseOptions options;
  options.vocabulary_id = "vocab-test";
  options.V = V;
  options.K = K;
  options.threads = threads;
  return CreateDatabase(options);
}

// {word 0: score}: its score against the query {word 0: 1} is exactly `score`.
VladDescriptor Scaled(float score) {
  VladDescriptor d;
  d.V = 2, d.K = 1, d.words = {0}, d.values = {score};
  return d;
}

ReferenceInfo At(const std::string& source, int64_t frame) {
  ReferenceInfo info;
  info.source = source;
  info.frame = frame;
  return info;
}

// Bit-exact float comparison that also matches NaN with NaN.
bool SameFloat(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b)); }

class HandRows : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = NewDatabase(2, 1, 1);
    // Source "a": frames 3, 5, 4, then 5 again (a second enrolment of the frame, higher), 8; "b":
    // frame 10; "c": frame 0. Ids 1..7 in this order.
    db_->Add(At("a", 3), Scaled(0.3f));
    db_->Add(At("a", 5), Scaled(0.5f));
    db_->Add(At("a", 4), Scaled(0.4f));
    db_->Add(At("b", 10), Scaled(0.9f));
    db_->Add(At("a", 5), Scaled(0.55f));
    db_->Add(At("c", 0), Scaled(-0.2f));
    db_->Add(At("a", 8), Scaled(0.1f));
  }
  std::unique_ptr<ReferenceDatabase> db_;
  const VladDescriptor query_ = Scaled(1.f);
};

TEST_F(HandRows, RowsPerSourceIndexedByFrame) {
  ScoresBySource all;
  const std::vector<Match> top = db_->SearchAndScoreAll(query_, TopK(3), &all);
  EXPECT_EQ(IdsOf(top), IdsOf(db_->Search(query_, TopK(3))));
  EXPECT_EQ(IdsOf(top), (std::vector<ReferenceId>{4, 5, 2}));
  // Sources in the order first enrolled; "a" spans frames 3..8, frames 6 and 7 empty; frame 5 keeps
  // the higher of its two references (id 5, 0.55).
  ASSERT_EQ(all.rows.size(), 3u);
  ASSERT_EQ(all.ids.size(), 3u);
  EXPECT_TRUE(all.skipped_sources.empty());
  EXPECT_EQ(all.rows[0].source, "a");
  EXPECT_EQ(all.rows[0].first_frame, 3);
  const float nan = NAN;
  const std::vector<float> a = {0.3f, 0.4f, 0.55f, nan, nan, 0.1f};
  ASSERT_EQ(all.rows[0].scores.size(), a.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(SameFloat(all.rows[0].scores[i], a[i])) << "frame " << 3 + i;
  EXPECT_EQ(all.ids[0], (std::vector<ReferenceId>{1, 3, 5, 0, 0, 7}));
  EXPECT_EQ(all.rows[1].source, "b");
  EXPECT_EQ(all.rows[1].first_frame, 10);
  EXPECT_EQ(all.rows[1].scores, (std::vector<float>{0.9f}));
  EXPECT_EQ(all.ids[1], (std::vector<ReferenceId>{4}));
  EXPECT_EQ(all.rows[2].source, "c");
  EXPECT_EQ(all.rows[2].scores, (std::vector<float>{-0.2f}));
}

TEST_F(HandRows, TiedReferencesOfOneFrameKeepTheLowerId) {
  db_->Add(At("b", 10), Scaled(0.9f));  // id 8, the same score as id 4
  ScoresBySource all;
  db_->SearchAndScoreAll(query_, TopK(1), &all);
  EXPECT_EQ(all.ids[1], (std::vector<ReferenceId>{4}));
}

TEST_F(HandRows, FiltersAndRecentExclusionLeaveReferencesOut) {
  SearchParams params = TopK(2);
  params.exclude_sources = {"b"};
  // Robot "a" querying at frame 8 without its last 3 frames (6, 7, 8): frame 8 goes, so its row
  // spans 3..5 only.
  params.recent.source = "a";
  params.recent.frame = 8;
  params.recent.last_frames = 3;
  ScoresBySource all;
  EXPECT_EQ(IdsOf(db_->SearchAndScoreAll(query_, params, &all)), (std::vector<ReferenceId>{5, 2}));
  ASSERT_EQ(all.rows.size(), 2u);
  EXPECT_EQ(all.rows[0].source, "a");
  EXPECT_EQ(all.rows[0].first_frame, 3);
  EXPECT_EQ(all.rows[0].scores, (std::vector<float>{0.3f, 0.4f, 0.55f}));
  EXPECT_EQ(all.rows[1].source, "c");
  params.include_sources = {"c"};
  db_->SearchAndScoreAll(query_, params, &all);  // the rows of an earlier call are replaced
  ASSERT_EQ(all.rows.size(), 1u);
  EXPECT_EQ(all.rows[0].source, "c");
}

TEST_F(HandRows, RemovedReferencesAreAbsent) {
  ASSERT_TRUE(db_->Remove(5));
  ASSERT_TRUE(db_->Remove(7));
  EXPECT_EQ(db_->RemoveSource("c"), 1u);
  ScoresBySource all;
  db_->SearchAndScoreAll(query_, TopK(10), &all);
  ASSERT_EQ(all.rows.size(), 2u);
  EXPECT_EQ(all.rows[0].scores, (std::vector<float>{0.3f, 0.4f, 0.5f}));  // id 2 at frame 5 now
  EXPECT_EQ(all.ids[0], (std::vector<ReferenceId>{1, 3, 2}));
  EXPECT_EQ(all.rows[1].source, "b");
}

TEST(SearchAndScoreAll, SparseSourcesAreSkippedNotAllocated) {
  auto db = NewDatabase(2, 1, 1);
  db->Add(At("dense", 0), Scaled(0.1f));
  db->Add(At("dense", 1), Scaled(0.2f));
  db->Add(At("sparse", 0), Scaled(0.3f));
  db->Add(At("sparse", kMaxScoreRowFrames), Scaled(0.4f));  // span kMaxScoreRowFrames + 1
  db->Add(At("edge", 0), Scaled(0.5f));
  db->Add(At("edge", kMaxScoreRowFrames - 1), Scaled(0.6f));  // span exactly the limit: kept
  db->Add(At("extreme", std::numeric_limits<int64_t>::min()), Scaled(0.7f));
  db->Add(At("extreme", std::numeric_limits<int64_t>::max()), Scaled(0.8f));  // span 2^64: no overflow
  ScoresBySource all;
  const std::vector<Match> top = db->SearchAndScoreAll(Scaled(1.f), TopK(2), &all);
  EXPECT_EQ(IdsOf(top), (std::vector<ReferenceId>{8, 7}));  // the top k still sees every reference
  ASSERT_EQ(all.rows.size(), 2u);
  EXPECT_EQ(all.rows[0].source, "dense");
  EXPECT_EQ(all.rows[1].source, "edge");
  EXPECT_EQ(all.rows[1].scores.size(), static_cast<size_t>(kMaxScoreRowFrames));
  EXPECT_EQ(all.rows[1].scores.back(), 0.6f);
  EXPECT_EQ(all.skipped_sources, (std::vector<std::string>{"sparse", "extreme"}));
}

TEST(SearchAndScoreAll, NeedsSomewhereToPutTheScores) {
  auto db = NewDatabase(2, 1, 1);
  EXPECT_VPR_ERROR(db->SearchAndScoreAll(Scaled(1.f), TopK(1), nullptr), "SearchAndScoreAll");
}

// The rows hold exactly Search's floats, whatever the thread count; the top k is Search's.
class SameFloats : public ::testing::TestWithParam<int> {};

TEST_P(SameFloats, AsSearchWithAnyThreads) {
  const int threads = GetParam();
  std::mt19937 rng(11);
  constexpr int V = 128, K = 384, N = 1500;
  auto db = NewDatabase(V, K, threads);
  std::uniform_int_distribution<int> source(0, 2), frame(0, 700);
  for (int i = 0; i < N; ++i)
    db->Add(At("robot" + std::to_string(source(rng)), frame(rng)), RandomDescriptor(rng, V, K, 22));
  for (int q = 0; q < 3; ++q) {
    const VladDescriptor query = RandomDescriptor(rng, V, K, 22);
    const std::vector<Match> every = db->Search(query, TopK(N));
    ScoresBySource all;
    const std::vector<Match> top = db->SearchAndScoreAll(query, TopK(10), &all);
    EXPECT_EQ(IdsOf(top), IdsOf(db->Search(query, TopK(10))));
    std::map<ReferenceId, float> score_of;
    for (const Match& m : every) score_of[m.id] = m.score;
    size_t cells = 0;
    for (size_t s = 0; s < all.rows.size(); ++s) {
      for (size_t i = 0; i < all.rows[s].scores.size(); ++i) {
        const ReferenceId id = all.ids[s][i];
        if (id == 0) {
          EXPECT_TRUE(std::isnan(all.rows[s].scores[i]));
          continue;
        }
        ++cells;
        EXPECT_TRUE(SameFloat(all.rows[s].scores[i], score_of.at(id))) << "reference " << id;
        ReferenceInfo info;
        ASSERT_TRUE(db->GetInfo(id, &info));
        EXPECT_EQ(info.source, all.rows[s].source);
        EXPECT_EQ(info.frame, all.rows[s].first_frame + static_cast<int64_t>(i));
      }
    }
    // 1500 references on 3 x 701 frames: some share a frame (one cell for them).
    EXPECT_GT(cells, 900u);
    EXPECT_LE(cells, static_cast<size_t>(N));
  }
}

INSTANTIATE_TEST_SUITE_P(Threads, SameFloats, ::testing::Values(1, 4));

}  // namespace
}  // namespace vpr
