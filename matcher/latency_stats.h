// Latency percentiles over a sliding window of the most recent requests, for the matcher's status.
#pragma once

#include <cstddef>
#include <mutex>
#include <vector>

namespace vpr::matcher {

struct LatencyPercentiles {
  float p50_ms = 0.f;
  float p90_ms = 0.f;
  float p99_ms = 0.f;
  size_t count = 0;  // samples in the window the percentiles were taken over
};

// Keeps the last `window` latencies in a ring. Percentiles use the nearest-rank definition: the
// p-th percentile of n sorted samples is sample ceil(p/100 * n) (1-based), so it is always a latency
// that was really observed; an empty window gives zeros.
// Thread-safety: Record and Percentiles may be called from any threads (one mutex).
class LatencyStats {
 public:
  explicit LatencyStats(size_t window = 1000);

  void Record(float ms);
  LatencyPercentiles Percentiles() const;

 private:
  mutable std::mutex mutex_;
  std::vector<float> ring_;
  size_t window_;
  size_t next_ = 0;  // slot the next sample overwrites once the ring is full
};

// Nearest-rank percentile of `samples` (reordered), p in (0, 100]; 0 for no samples.
float NearestRankPercentile(std::vector<float>& samples, double p);

}  // namespace vpr::matcher
