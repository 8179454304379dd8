#include "latency_stats.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <thread>

namespace vpr::matcher {
namespace {

TEST(LatencyStats, EmptyWindowGivesZeros) {
  const LatencyPercentiles p = LatencyStats(10).Percentiles();
  EXPECT_EQ(p.count, 0u);
  EXPECT_EQ(p.p50_ms, 0.f);
  EXPECT_EQ(p.p90_ms, 0.f);
  EXPECT_EQ(p.p99_ms, 0.f);
}

TEST(LatencyStats, NearestRankOverOneToHundred) {
  // Nearest rank of n = 100 sorted samples 1..100: p-th percentile is sample ceil(p) = p.
  std::vector<float> v(100);
  for (int i = 0; i < 100; ++i) v[i] = static_cast<float>(i + 1);
  std::shuffle(v.begin(), v.end(), std::mt19937(3));
  LatencyStats stats(1000);
  for (float x : v) stats.Record(x);
  const LatencyPercentiles p = stats.Percentiles();
  EXPECT_EQ(p.count, 100u);
  EXPECT_EQ(p.p50_ms, 50.f);
  EXPECT_EQ(p.p90_ms, 90.f);
  EXPECT_EQ(p.p99_ms, 99.f);
}

TEST(LatencyStats, NearestRankOverTenSamples) {
  // n = 10: ranks ceil(5) = 5, ceil(9) = 9, ceil(9.9) = 10 of the sorted 0.5, 1.0, ..., 5.0.
  LatencyStats stats(100);
  for (int i = 10; i >= 1; --i) stats.Record(0.5f * i);
  const LatencyPercentiles p = stats.Percentiles();
  EXPECT_EQ(p.p50_ms, 2.5f);
  EXPECT_EQ(p.p90_ms, 4.5f);
  EXPECT_EQ(p.p99_ms, 5.0f);
}

TEST(LatencyStats, OneSampleIsEveryPercentile) {
  LatencyStats stats(5);
  stats.Record(7.25f);
  const LatencyPercentiles p = stats.Percentiles();
  EXPECT_EQ(p.p50_ms, 7.25f);
  EXPECT_EQ(p.p99_ms, 7.25f);
}

TEST(LatencyStats, WindowKeepsOnlyTheMostRecent) {
  // Window 10, samples 1..20 (then 1000 once more than fits, evicting 11): the window holds 12..20, 1000.
  LatencyStats stats(10);
  for (int i = 1; i <= 20; ++i) stats.Record(static_cast<float>(i));
  LatencyPercentiles p = stats.Percentiles();
  EXPECT_EQ(p.count, 10u);
  EXPECT_EQ(p.p50_ms, 15.f);  // sorted 11..20, rank 5
  EXPECT_EQ(p.p90_ms, 19.f);
  EXPECT_EQ(p.p99_ms, 20.f);
  stats.Record(1000.f);
  p = stats.Percentiles();
  EXPECT_EQ(p.count, 10u);
  EXPECT_EQ(p.p50_ms, 16.f);  // sorted 12..20, 1000: rank 5 is 16
  EXPECT_EQ(p.p99_ms, 1000.f);
}

TEST(LatencyStats, PercentileHelperHandlesExtremes) {
  std::vector<float> v{3.f, 1.f, 2.f};
  EXPECT_EQ(NearestRankPercentile(v, 100), 3.f);
  EXPECT_EQ(NearestRankPercentile(v, 1), 1.f);
  EXPECT_EQ(NearestRankPercentile(v, 34), 2.f);  // ceil(1.02) = 2
  std::vector<float> none;
  EXPECT_EQ(NearestRankPercentile(none, 50), 0.f);
}

TEST(LatencyStats, ConcurrentRecordsAreAllCounted) {
  LatencyStats stats(10000);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < 500; ++i) stats.Record(static_cast<float>(t));
    });
  for (auto& t : threads) t.join();
  const LatencyPercentiles p = stats.Percentiles();
  EXPECT_EQ(p.count, 2000u);
  EXPECT_EQ(p.p50_ms, 1.f);  // 500 each of 0, 1, 2, 3: rank 1000 is the last 1
  EXPECT_EQ(p.p99_ms, 3.f);
}

}  // namespace
}  // namespace vpr::matcher
