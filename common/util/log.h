// Log lines of the services and the `vpr` tool: one line per event on stderr,
//   2025-03-01T12:00:00.123Z vpr-matcher[m1] warn: rejected source 'cam0' frame 12 from client ...
// (ISO-8601 UTC time, program, [id], level, message), filtered by level (--log-level). Events that
// repeat (the same rejection from the same client, the same bad frame from one camera) are
// rate-limited by a key: the first of a window is written, the others are counted and written as one
// line "... (repeated 523 times in the last 10 s)", so a flood of bad samples cannot flood the log.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <mutex>
#include <string>

#include "util/check.h"

namespace vpr {

enum class LogLevel { kError = 0, kWarn = 1, kInfo = 2, kDebug = 3 };

const char* ToString(LogLevel level);  // "error" | "warn" | "info" | "debug"
// The inverse of ToString; throws vpr::Error naming the value and the valid ones otherwise.
LogLevel ParseLogLevel(const std::string& name);

struct LogRecord {
  std::chrono::system_clock::time_point time;
  LogLevel level = LogLevel::kInfo;
  std::string program;  // e.g. "vpr-matcher"
  std::string id;       // e.g. the matcher id; empty = none
  std::string message;  // one line, no trailing newline
};

// "2025-03-01T12:00:00.123Z vpr-matcher[m1] warn: message" ("[id]" only when there is one).
std::string FormatLogLine(const LogRecord& record);

// The clocks a Logger reads: wall time for the stamp, steady time for the repeat windows. Tests
// inject their own.
struct LogClock {
  std::function<std::chrono::system_clock::time_point()> wall = [] { return std::chrono::system_clock::now(); };
  std::function<std::chrono::steady_clock::time_point()> steady = [] { return std::chrono::steady_clock::now(); };
};

struct LoggerOptions {
  std::string program = "vpr";                     // names the process in every line
  std::string id;                                  // names the instance (matcher id, client id); empty = none
  LogLevel level = LogLevel::kInfo;                // events less severe than this are dropped
  std::chrono::milliseconds repeat_window{10000};  // repeats of one key within it are counted, not written
  size_t max_repeat_keys = 4096;                   // keys tracked at most (then all pending counts are written)
};

// Thread-safe: every line is written whole, from any thread.
class Logger {
 public:
  using Sink = std::function<void(const LogRecord&)>;
  // `sink` receives every record written; default: FormatLogLine + '\n' to stderr.
  explicit Logger(LoggerOptions options = {}, Sink sink = nullptr, LogClock clock = {});

  void SetProgram(const std::string& program, const std::string& id = "");
  void SetSink(Sink sink);  // nullptr: stderr
  void SetId(const std::string& id);
  void SetLevel(LogLevel level);
  bool Enabled(LogLevel level) const;

  void Write(LogLevel level, const std::string& message);
  // Rate-limited by `key` (what makes two events the same, e.g. "rejected|client|reason"): the first
  // event of a key is written and opens a window of `repeat_window`; further events of the key in the
  // window are only counted. Once the window has passed (checked on every call and by FlushRepeats),
  // a count above 0 is written as the last suppressed message + " (repeated N times in the last W s)".
  void WriteRepeated(LogLevel level, const std::string& key, const std::string& message);
  // Writes the counts of the windows that have passed; with `all`, of every window (at exit).
  void FlushRepeats(bool all = false);

 private:
  struct Repeats {
    std::chrono::steady_clock::time_point window_start;
    LogLevel level = LogLevel::kInfo;
    size_t suppressed = 0;
    std::string last;  // the latest suppressed message
  };
  void Emit(LogLevel level, const std::string& message);  // under mutex_
  void FlushLocked(std::chrono::steady_clock::time_point now, bool all);
  void WriteSummary(const Repeats& r, std::chrono::steady_clock::time_point now);

  mutable std::mutex mutex_;
  LoggerOptions options_;
  Sink sink_;
  LogClock clock_;
  std::map<std::string, Repeats> repeats_;
  size_t pending_ = 0;  // keys with suppressed > 0
};

// The process's logger (stderr), configured by the command line (--log-level) and main (program, id).
Logger& ProcessLog();

template <typename... Args>
void LogError(const Args&... args) {
  ProcessLog().Write(LogLevel::kError, detail::Concat(args...));
}
template <typename... Args>
void LogWarn(const Args&... args) {
  ProcessLog().Write(LogLevel::kWarn, detail::Concat(args...));
}
template <typename... Args>
void LogInfo(const Args&... args) {
  if (ProcessLog().Enabled(LogLevel::kInfo)) ProcessLog().Write(LogLevel::kInfo, detail::Concat(args...));
}
template <typename... Args>
void LogDebug(const Args&... args) {
  if (ProcessLog().Enabled(LogLevel::kDebug)) ProcessLog().Write(LogLevel::kDebug, detail::Concat(args...));
}

}  // namespace vpr
