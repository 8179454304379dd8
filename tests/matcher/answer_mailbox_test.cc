#include "answer_mailbox.h"

#include <gtest/gtest.h>

#include <thread>

namespace vpr::client {
namespace {

using std::chrono::milliseconds;
using std::chrono::steady_clock;

vpr::msg::Answer AnswerFor(uint64_t seq, uint64_t reference_id) {
  vpr::msg::Answer a;
  a.sequence_number(seq);
  a.reference_id(reference_id);
  return a;
}

TEST(AnswerMailbox, HandsEachAnswerToItsRequest) {
  AnswerMailbox box;
  box.Expect(1);
  box.Expect(2);
  EXPECT_TRUE(box.Deliver(AnswerFor(2, 20)));
  EXPECT_TRUE(box.Deliver(AnswerFor(1, 10)));
  EXPECT_EQ(box.outstanding(), 2u);
  const auto deadline = steady_clock::now() + milliseconds(1000);
  EXPECT_EQ(box.Wait(1, deadline)->reference_id(), 10u);
  EXPECT_EQ(box.Wait(2, deadline)->reference_id(), 20u);
  EXPECT_EQ(box.outstanding(), 0u);
}

TEST(AnswerMailbox, DropsUnexpectedAndDuplicateAnswers) {
  AnswerMailbox box;
  EXPECT_FALSE(box.Deliver(AnswerFor(5, 1)));  // never sent
  box.Expect(5);
  EXPECT_TRUE(box.Deliver(AnswerFor(5, 1)));
  EXPECT_FALSE(box.Deliver(AnswerFor(5, 2)));  // a second matcher answering too: the first is kept
  EXPECT_EQ(box.TryTake(5)->reference_id(), 1u);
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
        got[s] = a ? a->reference_id() : 0;
      }
    });
  for (uint64_t s = 50; s >= 1; --s) box.Deliver(AnswerFor(s, 1000 + s));
  for (auto& w : waiters) w.join();
  for (uint64_t s = 1; s <= 50; ++s) EXPECT_EQ(got[s], 1000 + s);
}

}  // namespace
}  // namespace vpr::client
