// FrameOrder: each input's frames are released in the order they were taken, whatever order the
// workers finish them in; a failed frame blocks nothing; the number parked is bounded.
#include "extractor/frame_order.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <random>
#include <thread>
#include <vector>

namespace vpr::extractor {
namespace {

TEST(FrameOrder, ReleasesInTakeOrderWhateverOrderFramesFinishIn) {
  FrameOrder order(2, 10);
  std::vector<std::pair<int, uint64_t>> released;
  auto release = [&](int s, uint64_t p) { return [&released, s, p] { released.emplace_back(s, p); }; };
  for (int i = 0; i < 4; ++i) EXPECT_EQ(order.Take(0), static_cast<uint64_t>(i));
  EXPECT_EQ(order.Take(1), 0u);
  // Source 0 finishes 2, 3, 1 before 0; source 1's frame 0 is independent of source 0's.
  order.Done(0, 2, release(0, 2));
  order.Done(0, 3, release(0, 3));
  order.Done(0, 1, release(0, 1));
  EXPECT_TRUE(released.empty());
  order.Done(1, 0, release(1, 0));
  ASSERT_EQ(released.size(), 1u);
  order.Done(0, 0, release(0, 0));
  const std::vector<std::pair<int, uint64_t>> expected = {{1, 0}, {0, 0}, {0, 1}, {0, 2}, {0, 3}};
  EXPECT_EQ(released, expected);
}

TEST(FrameOrder, AFailedFrameReleasesItsPlaceAndBlocksNothing) {
  FrameOrder order(1, 10);
  for (int i = 0; i < 3; ++i) order.Take(0);
  std::vector<uint64_t> released;
  order.Done(0, 2, [&] { released.push_back(2); });
  order.Done(0, 0, [&] { released.push_back(0); });
  EXPECT_EQ(released, std::vector<uint64_t>{0});
  order.Done(0, 1, nullptr);  // frame 1 failed to encode: frame 2 goes at once
  EXPECT_EQ(released, (std::vector<uint64_t>{0, 2}));
}

TEST(FrameOrder, AFrameTooFarAheadWaitsUntilTheOldestIsReleased) {
  FrameOrder order(1, 2);
  for (int i = 0; i < 4; ++i) order.Take(0);
  order.Done(0, 1, nullptr);
  order.Done(0, 2, nullptr);  // 2 places ahead of 0: parked, within the bound
  std::atomic<bool> returned{false};
  std::thread late([&] {
    order.Done(0, 3, nullptr);  // 3 ahead of 0: waits
    returned = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_FALSE(returned) << "place 3 was parked while place 0 was still 3 places behind";
  order.Done(0, 0, nullptr);
  late.join();
  EXPECT_TRUE(returned);
}

TEST(FrameOrder, FourWorkersWithRandomTimesReleaseEverySourceInOrder) {
  constexpr int kSources = 2, kFrames = 200, kWorkers = 4;
  FrameOrder order(kSources, 2 * kWorkers);
  std::mutex pop;
  int next = 0;  // frames interleaved: frame i is source i % 2's (i / 2)th
  std::mutex out_mutex;
  std::vector<std::vector<uint64_t>> released(kSources);
  std::vector<std::thread> workers;
  for (int w = 0; w < kWorkers; ++w) {
    workers.emplace_back([&, w] {
      std::mt19937 rng(w);
      for (;;) {
        int source = 0;
        uint64_t place = 0;
        {
          std::lock_guard<std::mutex> lock(pop);
          if (next == 2 * kFrames) return;
          source = next++ % kSources;
          place = order.Take(source);
        }
        std::this_thread::sleep_for(std::chrono::microseconds(rng() % 2000));
        order.Done(source, place, [&, source, place] {
          std::lock_guard<std::mutex> lock(out_mutex);
          released[source].push_back(place);
        });
      }
    });
  }
  for (auto& t : workers) t.join();
  for (int s = 0; s < kSources; ++s) {
    ASSERT_EQ(released[s].size(), static_cast<size_t>(kFrames));
    for (int i = 0; i < kFrames; ++i) ASSERT_EQ(released[s][i], static_cast<uint64_t>(i)) << "source " << s;
  }
}

}  // namespace
}  // namespace vpr::extractor
