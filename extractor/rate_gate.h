// Keyframing by rate (--max-rate HZ): a robot's camera runs at 15-30 fps, place recognition needs 1-2
// frames a second. A frame is kept when at least 0.95/HZ seconds of capture time passed since the
// last kept one; the 5% slack keeps a camera running at exactly HZ (with jitter) from losing every
// second frame. Capture time is the header stamp, so a replayed bag keeps the same keyframes at any
// replay speed; a frame without a stamp (0) is timed by its arrival. A stamp earlier than the last
// kept one (a bag looped, a clock reset) is kept and restarts the count.
#pragma once

#include <cstdint>
#include <mutex>

namespace vpr::extractor {

class RateGate {
 public:
  // `max_rate_hz` > 0; 0 keeps every frame.
  explicit RateGate(double max_rate_hz);

  // Whether the frame captured at `stamp_ns` (0 = unknown: `arrival_ns` is used) is kept. Thread-safe.
  bool Keep(int64_t stamp_ns, int64_t arrival_ns);

 private:
  const int64_t min_gap_ns_;  // 0.95 / max_rate_hz seconds; 0 = keep all
  std::mutex mutex_;
  bool kept_any_ = false;
  int64_t last_kept_ns_ = 0;
};

}  // namespace vpr::extractor
