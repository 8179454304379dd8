// Timing helpers shared by the benchmarks in bench/: a stopwatch, order statistics of timing samples
// and the fixed-width rows of their tables.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace vpr::bench {

enum class ClockKind {
  kWall,       // monotonic wall clock: what a caller waits
  kThreadCpu,  // CPU time of the calling thread only: leaves out time spent waiting while other processes
               // hold the cores (not their cache pressure); blind to work on other threads (OpenCV's pool)
};

ClockKind ParseClockKind(const std::string& name);  // "wall" | "cpu"; throws otherwise
const char* ToString(ClockKind kind);

// Elapsed time on one clock, in ms.
class Stopwatch {
 public:
  explicit Stopwatch(ClockKind kind = ClockKind::kWall) : kind_(kind), start_(Now(kind)) {}
  void Restart() { start_ = Now(kind_); }
  double ElapsedMs() const { return (Now(kind_) - start_) * 1e3; }

 private:
  static double Now(ClockKind kind);  // seconds
  ClockKind kind_;
  double start_;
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
// Nearest rank: the ceil(q n)-th smallest sample (q in (0, 1]); throws when `samples` is empty.
double Percentile(std::vector<double> samples, double q);

// Table of per-stage rows: "label  median  p90  mean  min", values multiplied by `scale` and printed
// with `decimals` digits after the point, then an optional note.
void PrintStatsHeader(const std::string& unit);
void PrintStatsRow(const std::string& label, const Stats& stats, double scale = 1.0, int decimals = 3,
                   const std::string& note = "");

// /proc/loadavg's three averages: on a 2-core machine anything else running skews the numbers.
std::string LoadAverage();

}  // namespace vpr::bench
