#include "util/progress.h"

#include <cstdio>
#include <unistd.h>

namespace vpr {

Progress::Progress(std::string label, int total, bool enabled)
    : label_(std::move(label)), total_(total), enabled_(enabled), start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

Progress::~Progress() { Finish(); }

void Progress::Tick(int count) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ += count;
  const auto now = std::chrono::steady_clock::now();
  // On a terminal the line is rewritten in place twice a second; in a log, a line every 5 s.
  const auto interval = std::chrono::milliseconds(isatty(fileno(stderr)) ? 500 : 5000);
  if (now - last_print_ > interval) {
    last_print_ = now;
    Print(false);
  }
}

void Progress::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  Print(true);
}

void Progress::Print(bool final_line) {
  if (!enabled_) return;
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = secs > 0 ? done_ / secs : 0.0;
  const bool tty = isatty(fileno(stderr));
  std::fprintf(stderr, "%s%s: %d/%d (%.1f/s, %.1f s)%s", tty ? "\r" : "", label_.c_str(), done_, total_, rate, secs,
               (final_line || !tty) ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace vpr
