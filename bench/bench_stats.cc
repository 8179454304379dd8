#include "bench_stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <numeric>

#include "util/check.h"

namespace vpr::bench {

namespace {
constexpr int kLabelWidth = 46;

double NearestRank(const std::vector<double>& sorted, double q) {
  const size_t rank = static_cast<size_t>(std::ceil(q * static_cast<double>(sorted.size())));
  return sorted[std::max<size_t>(rank, 1) - 1];
}
}  // namespace

ClockKind ParseClockKind(const std::string& name) {
  if (name == "wall") return ClockKind::kWall;
  if (name == "cpu") return ClockKind::kThreadCpu;
  Fail("unknown clock '", name, "'; use 'wall' or 'cpu'");
}

const char* ToString(ClockKind kind) {
  return kind == ClockKind::kWall ? "wall clock" : "thread CPU time (CLOCK_THREAD_CPUTIME_ID)";
}

double Stopwatch::Now(ClockKind kind) {
  timespec t{};
  clock_gettime(kind == ClockKind::kWall ? CLOCK_MONOTONIC : CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

Stats Summarize(std::vector<double> samples) {
  VPR_CHECK(!samples.empty(), "bench: no timing samples to summarise");
  std::sort(samples.begin(), samples.end());
  const size_t n = samples.size();
  Stats s;
  s.count = n;
  s.median = n % 2 ? samples[n / 2] : 0.5 * (samples[n / 2 - 1] + samples[n / 2]);
  s.p90 = NearestRank(samples, 0.9);
  s.mean = std::accumulate(samples.begin(), samples.end(), 0.0) / static_cast<double>(n);
  s.min = samples.front();
  return s;
}

double Percentile(std::vector<double> samples, double q) {
  VPR_CHECK(!samples.empty(), "bench: no timing samples for a percentile");
  std::sort(samples.begin(), samples.end());
  return NearestRank(samples, q);
}

void PrintStatsHeader(const std::string& unit) {
  std::printf("  %-*s %10s %10s %10s %10s\n", kLabelWidth, ("stage (" + unit + ")").c_str(), "median", "p90", "mean",
              "min");
}

void PrintStatsRow(const std::string& label, const Stats& stats, double scale, int decimals, const std::string& note) {
  std::printf("  %-*s %10.*f %10.*f %10.*f %10.*f%s%s\n", kLabelWidth, label.c_str(), decimals, stats.median * scale,
              decimals, stats.p90 * scale, decimals, stats.mean * scale, decimals, stats.min * scale,
              note.empty() ? "" : "  ", note.c_str());
}

std::string LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

}  // namespace vpr::bench
