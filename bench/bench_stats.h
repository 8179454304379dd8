// Timing helpers shared by the benchmarks in bench/: a stopwatch, order statistics of timing samples
// and the fixed-width rows of their tables.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

namespace vpr::bench {

// Wall-clock time on the monotonic clock.
class Stopwatch {
 public:
  Stopwatch() : start_(Clock::now()) {}
  void Restart() { start_ = Clock::now(); }
  double ElapsedMs() const { return std::chrono::duration<double, std::milli>(Clock::now() - start_).count(); }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_;
};

// Order statistics of one stage's samples (all in the samples' unit).
struct Stats {
  size_t count = 0;
  double median = 0.0;  // mean of the two middle samples when the count is even
  double p90 = 0.0;     // nearest rank: the ceil(0.9 n)-th smallest sample
  double mean = 0.0;
  double min = 0.0;
};

// Throws vpr::Error when `samples` is empty.
Stats Summarize(std::vector<double> samples);

// Table of per-stage rows: "label  median  p90  mean  min", values multiplied by `scale` and printed
// with `decimals` digits after the point, then an optional note.
void PrintStatsHeader(const std::string& unit);
void PrintStatsRow(const std::string& label, const Stats& stats, double scale = 1.0, int decimals = 3,
                   const std::string& note = "");

}  // namespace vpr::bench
