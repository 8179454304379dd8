// A log that a flood of bad samples must not drown: at most `lines` lines per `period`; the lines left
// out are counted, and the next line that passes says how many.
#pragma once

#include <chrono>
#include <cstdint>
#include <mutex>

namespace vpr::matcher {

// Thread-safe.
class LogLimiter {
 public:
  using Clock = std::chrono::steady_clock;

  LogLimiter(int lines, Clock::duration period) : lines_(lines), period_(period) {}

  // Whether to print a line now; when true, `*left_out` is the number of lines refused since the last
  // one printed.
  bool Allow(uint64_t* left_out) {
    std::lock_guard<std::mutex> lock(mutex_);
    const Clock::time_point now = Clock::now();
    if (now - window_start_ >= period_) {
      window_start_ = now;
      printed_ = 0;
    }
    if (printed_ >= lines_) {
      ++left_out_;
      return false;
    }
    ++printed_;
    *left_out = left_out_;
    left_out_ = 0;
    return true;
  }

 private:
  const int lines_;
  const Clock::duration period_;
  std::mutex mutex_;
  Clock::time_point window_start_{};
  int printed_ = 0;
  uint64_t left_out_ = 0;
};

}  // namespace vpr::matcher
