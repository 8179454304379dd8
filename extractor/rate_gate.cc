#include "extractor/rate_gate.h"

#include <cmath>

namespace vpr::extractor {

namespace {
constexpr double kSlack = 0.95;  // see rate_gate.h
}

RateGate::RateGate(double max_rate_hz)
    : min_gap_ns_(max_rate_hz > 0 ? static_cast<int64_t>(std::llround(kSlack * 1e9 / max_rate_hz)) : 0) {}

bool RateGate::Keep(int64_t stamp_ns, int64_t arrival_ns) {
  if (min_gap_ns_ == 0) return true;
  const int64_t t = stamp_ns != 0 ? stamp_ns : arrival_ns;
  std::lock_guard<std::mutex> lock(mutex_);
  if (kept_any_ && t >= last_kept_ns_ && t - last_kept_ns_ < min_gap_ns_) return false;
  kept_any_ = true;
  last_kept_ns_ = t;
  return true;
}

}  // namespace vpr::extractor
