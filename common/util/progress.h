// Progress line for long runs: "label: done/total (rate/s)" on stderr, refreshed twice a second on a terminal, every 5 s in a log.
#pragma once

#include <chrono>
#include <mutex>
#include <string>

namespace vpr {

// Thread-safe: workers may call Tick() concurrently.
class Progress {
 public:
  Progress(std::string label, int total, bool enabled = true);
  ~Progress();
  void Tick(int count = 1);
  void Finish();

 private:
  void Print(bool final_line);
  std::string label_;
  int total_;
  int done_ = 0;
  bool enabled_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_, last_print_;
  std::mutex mutex_;
};

}  // namespace vpr
