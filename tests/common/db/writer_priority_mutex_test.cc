// The readers-writer lock of the reference database (common/db/writer_priority_mutex.h): readers
// share it, and a writer gets in while readers keep arriving (std::shared_mutex fails the latter).
#include "db/writer_priority_mutex.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

namespace vpr {
namespace {

using Clock = std::chrono::steady_clock;

TEST(WriterPriorityMutex, ReadersHoldItTogether) {
  WriterPriorityMutex m;
  std::atomic<int> inside{0};
  std::atomic<bool> met{false};
  const auto deadline = Clock::now() + std::chrono::seconds(5);
  auto reader = [&] {
    std::shared_lock<WriterPriorityMutex> lock(m);
    ++inside;
    while (inside.load() < 2 && Clock::now() < deadline) std::this_thread::yield();
    if (inside.load() == 2) met = true;
  };
  std::thread a(reader), b(reader);
  a.join();
  b.join();
  EXPECT_TRUE(met.load()) << "the second reader could not enter while the first held the lock";
}

TEST(WriterPriorityMutex, WriterIsNotStarvedByOverlappingReaders) {
  WriterPriorityMutex m;
  std::atomic<bool> writer_done{false};
  const auto deadline = Clock::now() + std::chrono::seconds(5);
  // Three readers in a loop, each holding the lock 2 ms, staggered so one always holds it: a
  // reader-preferring lock (glibc's, behind std::shared_mutex) lets them in ahead of the writer
  // until they stop at the deadline.
  auto reader = [&](int delay_ms) {
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    while (!writer_done.load() && Clock::now() < deadline) {
      std::shared_lock<WriterPriorityMutex> lock(m);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  };
  std::thread a(reader, 0), b(reader, 1), c(reader, 1);
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  int value = 0;
  for (int i = 0; i < 10; ++i) {
    std::unique_lock<WriterPriorityMutex> lock(m);
    ++value;
  }
  const bool before_deadline = Clock::now() < deadline;
  writer_done = true;
  a.join();
  b.join();
  c.join();
  EXPECT_EQ(value, 10);
  EXPECT_TRUE(before_deadline) << "the writer only got the lock once the readers gave up";
}

}  // namespace
}  // namespace vpr
