// The client's merge of the shards' answers, on hand-made answers: merged top-k, ties, k, partial
// answers and errors (no DDS).
#include "shard_merge.h"

#include <gtest/gtest.h>

#include "testing/test_support.h"

namespace vpr::client {
namespace {

using std::chrono::milliseconds;

vpr_msgs::msg::Match M(ReferenceId id, float score) {
  vpr_msgs::msg::Match m;
  m.reference_id(id);
  m.score(score);
  m.source("s" + std::to_string(id));
  m.frame(static_cast<int64_t>(id) * 10);
  return m;
}

// Shard `index` of 3 answering request 9 with `matches` (searched with top_k 4, threshold 0.92).
vpr_msgs::msg::Answer Shard(uint32_t index, std::vector<vpr_msgs::msg::Match> matches, uint64_t database_size = 10) {
  vpr_msgs::msg::Answer a;
  a.client_id("c");
  a.sequence_number(9);
  a.kind(vpr_msgs::msg::ANSWER_MATCHES);
  a.matcher_id("m" + std::to_string(index));
  a.shard_index(index);
  a.shard_count(3);
  a.top_k(4);
  a.threshold(0.92f);
  a.database_size(database_size);
  a.match_ms(1.f + index);
  a.matches(std::move(matches));
  a.known_place(!a.matches().empty() && a.matches().front().score() >= 0.92f);
  return a;
}

vpr_msgs::msg::Answer Refusal(uint32_t index, const std::string& why) {
  vpr_msgs::msg::Answer a = Shard(index, {});
  a.kind(vpr_msgs::msg::ANSWER_ERROR);
  a.error(why);
  return a;
}

Collected Query(std::vector<vpr_msgs::msg::Answer> answers, int k) {
  Collected c;
  c.expectation.request = Expectation::Request::kQuery;
  c.expectation.k = k;
  c.shard_count = 3;
  c.answers = std::move(answers);
  return c;
}

std::vector<ReferenceId> Ids(const QueryAnswer& q) {
  std::vector<ReferenceId> ids;
  for (const MatchInfo& m : q.matches) ids.push_back(m.reference_id);
  return ids;
}

TEST(ShardMerge, MergesTheShardsTopKByScoreThenLowerId) {
  // Shard lists as each shard would send them (best first); the answers arrive in any order.
  const Collected c = Query({Shard(2, {M(5, 0.95f), M(8, 0.2f)}), Shard(0, {M(3, 0.9f), M(6, 0.5f)}),
                             Shard(1, {M(4, 0.8f), M(7, 0.5f)})},
                            5);
  const QueryAnswer q = MergeQueryAnswers(c, milliseconds(500));
  // 0.95, 0.9, 0.8, then the tie at 0.5: id 6 before id 7; cut at k = 5 (8 is out).
  EXPECT_EQ(Ids(q), (std::vector<ReferenceId>{5, 3, 4, 6, 7}));
  EXPECT_FLOAT_EQ(q.matches[0].score, 0.95f);
  EXPECT_EQ(q.matches[1].source, "s3");
  EXPECT_EQ(q.matches[1].frame, 30);
  EXPECT_TRUE(q.known_place);  // 0.95 >= 0.92, although shards 0 and 1 alone are new places
  EXPECT_FALSE(q.partial);
  EXPECT_EQ(q.shard_count, 3u);
  EXPECT_EQ(q.shards_answered, (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_EQ(q.database_size, 30u);
  EXPECT_FLOAT_EQ(q.match_ms, 3.f);  // the slowest shard
  EXPECT_EQ(q.matcher_id, "m0,m1,m2");
  EXPECT_EQ(q.error, "");
}

TEST(ShardMerge, KZeroCutsAtTheShardsTopK) {
  const Collected c = Query({Shard(0, {M(3, 0.9f), M(6, 0.5f), M(9, 0.4f)}), Shard(1, {M(4, 0.8f), M(7, 0.3f)}),
                             Shard(2, {M(5, 0.1f)})},
                            0);
  EXPECT_EQ(Ids(MergeQueryAnswers(c, milliseconds(500))), (std::vector<ReferenceId>{3, 4, 6, 9}));  // top_k 4
}

TEST(ShardMerge, AMissingShardMakesItPartial) {
  const Collected c = Query({Shard(0, {M(3, 0.5f)}), Shard(2, {M(5, 0.7f)})}, 3);
  const QueryAnswer q = MergeQueryAnswers(c, milliseconds(500));
  EXPECT_EQ(Ids(q), (std::vector<ReferenceId>{5, 3}));
  EXPECT_TRUE(q.partial);
  EXPECT_EQ(q.shards_answered, (std::vector<uint32_t>{0, 2}));
  EXPECT_EQ(q.error, "shard 1 of 3 did not answer within 500 ms");
  EXPECT_EQ(q.database_size, 20u);
}

TEST(ShardMerge, AShardsRefusalIsSurfacedWithTheOthersMerge) {
  const Collected c = Query({Shard(0, {M(3, 0.5f)}), Refusal(1, "database busy"), Shard(2, {M(5, 0.7f)})}, 3);
  const QueryAnswer q = MergeQueryAnswers(c, milliseconds(500));
  EXPECT_EQ(Ids(q), (std::vector<ReferenceId>{5, 3}));
  EXPECT_TRUE(q.partial);
  EXPECT_EQ(q.error, "shard 1 of 3: matcher 'm1' refused request 9: database busy");
}

TEST(ShardMerge, EveryShardRefusingThrowsTheRefusal) {
  const Collected c = Query({Refusal(1, "bad vocabulary"), Refusal(0, "bad vocabulary")}, 3);
  EXPECT_VPR_ERROR(MergeQueryAnswers(c, milliseconds(500)), "matcher 'm0' refused request 9: bad vocabulary");
  const vpr_msgs::msg::Answer combined = CombinedAnswer(c, milliseconds(500));
  EXPECT_EQ(combined.kind(), vpr_msgs::msg::ANSWER_ERROR);
  EXPECT_EQ(combined.error(), "bad vocabulary");
}

TEST(ShardMerge, AnUnshardedAnswerIsPassedThrough) {
  vpr_msgs::msg::Answer a = Shard(0, {M(1, 0.5f), M(2, 0.4f)});
  a.shard_count(1);
  a.known_place(true);  // the matcher's own verdict is kept
  Collected c = Query({a}, 0);
  c.shard_count = 1;
  const QueryAnswer q = MergeQueryAnswers(c, milliseconds(500));
  EXPECT_EQ(Ids(q), (std::vector<ReferenceId>{1, 2}));
  EXPECT_TRUE(q.known_place);
  EXPECT_FALSE(q.partial);
  EXPECT_EQ(q.matcher_id, "m0");
  EXPECT_EQ(q.database_size, 10u);
}

TEST(ShardMerge, CommandsNeedEveryShardDone) {
  auto done = [](uint32_t index) {
    vpr_msgs::msg::Answer a = Shard(index, {}, 5 + index);
    a.kind(vpr_msgs::msg::ANSWER_DONE);
    return a;
  };
  Collected c;
  c.expectation.request = Expectation::Request::kCommand;
  c.shard_count = 3;
  c.answers = {done(2), done(0), done(1)};
  const vpr_msgs::msg::Answer a = CheckCommandAnswers(c, milliseconds(400));
  EXPECT_EQ(a.matcher_id(), "m0");
  EXPECT_EQ(a.database_size(), 18u);  // 5 + 6 + 7
  c.answers = {done(2), done(0)};
  EXPECT_VPR_ERROR(CheckCommandAnswers(c, milliseconds(400)), "shard 1 of 3 did not answer within 400 ms");
  c.answers = {done(2), done(0), Refusal(1, "disk full")};
  EXPECT_VPR_ERROR(CheckCommandAnswers(c, milliseconds(400)), "matcher 'm1' refused request 9: disk full");
}

}  // namespace
}  // namespace vpr::client
