#include "answer_mailbox.h"

#include <gtest/gtest.h>

#include <thread>

namespace vpr::client {
namespace {

using std::chrono::milliseconds;
using std::chrono::steady_clock;

vpr_msgs::msg::Answer AnswerFor(uint64_t seq, uint64_t reference_id) {
  vpr_msgs::msg::Answer a;
  a.sequence_number(seq);
  a.reference_id(reference_id);
  return a;
}

// An answer of shard `index` of `count` to request `seq`.
vpr_msgs::msg::Answer ShardAnswer(uint64_t seq, uint32_t index, uint32_t count) {
  vpr_msgs::msg::Answer a = AnswerFor(seq, 100 + index);
  a.shard_index(index);
  a.shard_count(count);
  return a;
}

Expectation EveryShard(uint32_t shards = 0) {
  Expectation e;
  e.request = Expectation::Request::kQuery;
  e.shards = shards;
  return e;
}

TEST(AnswerMailbox, HandsEachAnswerToItsRequest) {
  AnswerMailbox box;
  box.Expect(1);
  box.Expect(2);
  EXPECT_TRUE(box.Deliver(AnswerFor(2, 20)));
  EXPECT_TRUE(box.Deliver(AnswerFor(1, 10)));
  EXPECT_EQ(box.outstanding(), 2u);
  const auto deadline = steady_clock::now() + milliseconds(1000);
  EXPECT_EQ(box.Wait(1, deadline)->answers.front().reference_id(), 10u);
  EXPECT_EQ(box.Wait(2, deadline)->answers.front().reference_id(), 20u);
  EXPECT_EQ(box.outstanding(), 0u);
}

TEST(AnswerMailbox, DropsUnexpectedAndDuplicateAnswers) {
  AnswerMailbox box;
  EXPECT_FALSE(box.Deliver(AnswerFor(5, 1)));  // never sent
  box.Expect(5);
  EXPECT_TRUE(box.Deliver(AnswerFor(5, 1)));
  EXPECT_FALSE(box.Deliver(AnswerFor(5, 2)));  // a second matcher answering too: the first is kept
  EXPECT_EQ(box.TryTake(5)->answers.front().reference_id(), 1u);
  EXPECT_FALSE(box.TryTake(5).has_value());
}

TEST(AnswerMailbox, ForgetsARequestAfterItsDeadline) {
  AnswerMailbox box;
  box.Expect(3);
  EXPECT_FALSE(box.Wait(3, steady_clock::now() + milliseconds(20)).has_value());
  EXPECT_EQ(box.outstanding(), 0u);
  EXPECT_FALSE(box.Deliver(AnswerFor(3, 1))) << "a late answer of an abandoned request was kept";
  EXPECT_FALSE(box.Wait(99, steady_clock::now() + milliseconds(1000)).has_value()) << "never expected";
}

TEST(AnswerMailbox, TryTakeLeavesAPendingRequestExpected) {
  AnswerMailbox box;
  box.Expect(4);
  EXPECT_FALSE(box.TryTake(4).has_value());
  EXPECT_EQ(box.outstanding(), 1u);
  box.Forget(4);
  EXPECT_EQ(box.outstanding(), 0u);
}

TEST(AnswerMailbox, WakesAWaiterWhenItsAnswerArrives) {
  AnswerMailbox box;
  for (uint64_t s = 1; s <= 50; ++s) box.Expect(s);
  std::vector<uint64_t> got(51, 0);
  std::vector<std::thread> waiters;
  for (int t = 0; t < 2; ++t)
    waiters.emplace_back([&, t] {
      for (uint64_t s = 1 + t; s <= 50; s += 2) {
        const auto a = box.Wait(s, steady_clock::now() + milliseconds(10000));
        got[s] = a ? a->answers.front().reference_id() : 0;
      }
    });
  for (uint64_t s = 50; s >= 1; --s) box.Deliver(AnswerFor(s, 1000 + s));
  for (auto& w : waiters) w.join();
  for (uint64_t s = 1; s <= 50; ++s) EXPECT_EQ(got[s], 1000 + s);
}

TEST(AnswerMailbox, CollectsOneAnswerPerShardUntilEveryShardAnswered) {
  AnswerMailbox box;
  box.Expect(7, EveryShard());
  EXPECT_TRUE(box.Deliver(ShardAnswer(7, 1, 3)));
  EXPECT_FALSE(box.TryTake(7).has_value()) << "complete after 1 of 3 shards";
  EXPECT_FALSE(box.Deliver(ShardAnswer(7, 1, 3))) << "a shard's second answer was kept";
  EXPECT_TRUE(box.Deliver(ShardAnswer(7, 0, 3)));
  EXPECT_FALSE(box.TryTake(7).has_value());
  EXPECT_TRUE(box.Deliver(ShardAnswer(7, 2, 3)));
  const std::optional<Collected> c = box.TryTake(7);
  ASSERT_TRUE(c.has_value());
  EXPECT_TRUE(c->complete);
  EXPECT_EQ(c->shard_count, 3u);
  ASSERT_EQ(c->answers.size(), 3u);
  // Arrival order.
  EXPECT_EQ(c->answers[0].shard_index(), 1u);
  EXPECT_EQ(c->answers[1].shard_index(), 0u);
  EXPECT_EQ(c->answers[2].shard_index(), 2u);
  EXPECT_FALSE(box.Deliver(ShardAnswer(7, 0, 3))) << "taken requests expect nothing more";
}

TEST(AnswerMailbox, AGivenShardCountOverridesTheAnswers) {
  AnswerMailbox box;
  box.Expect(8, EveryShard(2));
  EXPECT_TRUE(box.Deliver(ShardAnswer(8, 0, 3)));
  EXPECT_TRUE(box.Deliver(ShardAnswer(8, 1, 3)));
  const std::optional<Collected> c = box.TryTake(8);
  ASSERT_TRUE(c.has_value()) << "2 of the 2 shards expected answered";
  EXPECT_EQ(c->shard_count, 2u);
}

TEST(AnswerMailbox, AnAnswerWithoutShardCountIsOneShardOfOne) {
  AnswerMailbox box;
  box.Expect(9, EveryShard());
  EXPECT_TRUE(box.Deliver(AnswerFor(9, 5)));  // shard_index 0, shard_count 0: an unsharded peer
  const std::optional<Collected> c = box.TryTake(9);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->shard_count, 1u);
}

TEST(AnswerMailbox, AtTheDeadlineHandsOutWhatArrived) {
  AnswerMailbox box;
  box.Expect(10, EveryShard());
  box.Deliver(ShardAnswer(10, 0, 3));
  box.Deliver(ShardAnswer(10, 2, 3));
  const auto start = steady_clock::now();
  const std::optional<Collected> c = box.Wait(10, start + milliseconds(30));
  EXPECT_GE(steady_clock::now() - start, milliseconds(30)) << "returned before the deadline while incomplete";
  ASSERT_TRUE(c.has_value());
  EXPECT_FALSE(c->complete);
  EXPECT_EQ(c->shard_count, 3u);
  EXPECT_EQ(c->answers.size(), 2u);
  EXPECT_EQ(box.outstanding(), 0u);
  EXPECT_FALSE(box.Deliver(ShardAnswer(10, 1, 3))) << "a late shard's answer was kept";
}

TEST(AnswerMailbox, AnEnrolmentIsCompleteWithItsOneAnswer) {
  AnswerMailbox box;
  box.Expect(11);  // an enrolment: only the owning shard answers
  EXPECT_TRUE(box.Deliver(ShardAnswer(11, 2, 3)));
  EXPECT_FALSE(box.Deliver(ShardAnswer(11, 0, 3)));
  const std::optional<Collected> c = box.TryTake(11);
  ASSERT_TRUE(c.has_value());
  ASSERT_EQ(c->answers.size(), 1u);
  EXPECT_EQ(c->answers[0].shard_index(), 2u);
}

}  // namespace
}  // namespace vpr::client
