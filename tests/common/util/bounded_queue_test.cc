// BoundedQueue: back-pressure (Push waits for space), TryPush fails when full, Close wakes everyone
// and leaves what was queued to be drained. Waiting threads are observed through the queue itself,
// never through sleeps.
#include "util/bounded_queue.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace vpr {
namespace {

TEST(BoundedQueue, FifoWithinCapacity) {
  BoundedQueue<int> q(3);
  EXPECT_TRUE(q.Push(1));
  EXPECT_TRUE(q.TryPush(2));
  EXPECT_TRUE(q.Push(3));
  EXPECT_EQ(q.size(), 3u);
  EXPECT_EQ(q.Pop(), std::optional<int>(1));
  EXPECT_EQ(q.Pop(), std::optional<int>(2));
  EXPECT_EQ(q.Pop(), std::optional<int>(3));
}

TEST(BoundedQueue, TryPushFailsWhenFullAndLeavesTheItem) {
  BoundedQueue<std::string> q(1);
  std::string a = "a", b = "b";
  EXPECT_TRUE(q.TryPush(std::move(a)));
  EXPECT_FALSE(q.TryPush(std::move(b)));
  EXPECT_EQ(b, "b");  // not moved from: the caller still owns (and counts) the dropped item
  EXPECT_EQ(q.size(), 1u);
}

TEST(BoundedQueue, PushWaitsForSpaceNothingIsLost) {
  BoundedQueue<int> q(2);
  constexpr int kItems = 1000;
  std::thread producer([&] {
    for (int i = 0; i < kItems; ++i) ASSERT_TRUE(q.Push(int{i}));
    q.Close();
  });
  int expected = 0;
  size_t max_size = 0;
  while (std::optional<int> v = q.Pop()) {
    EXPECT_EQ(*v, expected++);
    max_size = std::max(max_size, q.size());
  }
  producer.join();
  EXPECT_EQ(expected, kItems);
  EXPECT_LE(max_size, 2u);
}

TEST(BoundedQueue, CloseReleasesAWaitingProducerAndDrainsTheRest) {
  BoundedQueue<int> q(1);
  ASSERT_TRUE(q.Push(1));
  std::atomic<int> result{-1};
  std::thread producer([&] { result = q.Push(2) ? 1 : 0; });  // blocks: the queue is full
  q.Close();
  producer.join();
  EXPECT_EQ(result, 0);                         // refused after Close
  EXPECT_EQ(q.Pop(), std::optional<int>(1));    // what was queued is still delivered
  EXPECT_EQ(q.Pop(), std::nullopt);
  int x = 3;
  EXPECT_FALSE(q.TryPush(std::move(x)));
}

TEST(BoundedQueue, CloseReleasesWaitingConsumers) {
  BoundedQueue<int> q(4);
  std::thread consumer([&] { EXPECT_EQ(q.Pop(), std::nullopt); });
  q.Close();
  consumer.join();
}

TEST(BoundedQueue, ZeroCapacityIsRefused) { EXPECT_THROW(BoundedQueue<int>(0), vpr::Error); }

}  // namespace
}  // namespace vpr
