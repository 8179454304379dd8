#include "latency_stats.h"

#include <algorithm>
#include <cmath>

#include "util/check.h"

namespace vpr::matcher {

LatencyStats::LatencyStats(size_t window) : window_(window) {
  VPR_CHECK(window > 0, "latency window must hold at least one sample");
  ring_.reserve(window);
}

void LatencyStats::Record(float ms) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (ring_.size() < window_) {
    ring_.push_back(ms);
    return;
  }
  ring_[next_] = ms;
  next_ = (next_ + 1) % window_;
}

LatencyPercentiles LatencyStats::Percentiles() const {
  std::vector<float> copy;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    copy = ring_;
  }
  LatencyPercentiles out;
  out.count = copy.size();
  out.p50_ms = NearestRankPercentile(copy, 50);
  out.p90_ms = NearestRankPercentile(copy, 90);
  out.p99_ms = NearestRankPercentile(copy, 99);
  return out;
}

float NearestRankPercentile(std::vector<float>& samples, double p) {
  if (samples.empty()) return 0.f;
  const double n = static_cast<double>(samples.size());
  // ceil(p/100 * n) as a 1-based rank, clamped to [1, n]; the small epsilon keeps 0.9 * 10 = 9 from
  // rounding up to 10 through floating-point error.
  size_t rank = static_cast<size_t>(std::ceil(p / 100.0 * n - 1e-9));
  rank = std::clamp<size_t>(rank, 1, samples.size());
  std::nth_element(samples.begin(), samples.begin() + (rank - 1), samples.end());
  return samples[rank - 1];
}

}  // namespace vpr::matcher
