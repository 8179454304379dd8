#include "util/log.h"

#include <cstdio>
#include <ctime>

namespace vpr {

const char* ToString(LogLevel level) {
  switch (level) {
    case LogLevel::kError: return "error";
    case LogLevel::kWarn: return "warn";
    case LogLevel::kInfo: return "info";
    case LogLevel::kDebug: return "debug";
  }
  return "?";
}

LogLevel ParseLogLevel(const std::string& name) {
  for (LogLevel l : {LogLevel::kError, LogLevel::kWarn, LogLevel::kInfo, LogLevel::kDebug})
    if (name == ToString(l)) return l;
  Fail("log level '", name, "' is not one of error, warn, info, debug");
}

std::string FormatLogLine(const LogRecord& r) {
  using namespace std::chrono;
  const auto since_epoch = r.time.time_since_epoch();
  const std::time_t seconds = static_cast<std::time_t>(duration_cast<std::chrono::seconds>(since_epoch).count());
  const long long millis = duration_cast<milliseconds>(since_epoch).count() % 1000;
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char stamp[64];
  std::snprintf(stamp, sizeof stamp, "%04d-%02d-%02dT%02d:%02d:%02d.%03lldZ", utc.tm_year + 1900, utc.tm_mon + 1,
                utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec, millis < 0 ? millis + 1000 : millis);
  std::string line = stamp;
  line += ' ';
  line += r.program;
  if (!r.id.empty()) line += "[" + r.id + "]";
  line += ' ';
  line += ToString(r.level);
  line += ": ";
  line += r.message;
  return line;
}

namespace {
void WriteToStderr(const LogRecord& r) {
  const std::string line = FormatLogLine(r) + "\n";
  std::fwrite(line.data(), 1, line.size(), stderr);
  std::fflush(stderr);
}

// "10 s", "2.5 s".
std::string Seconds(std::chrono::steady_clock::duration d) {
  const double s = std::chrono::duration<double>(d).count();
  char text[32];
  std::snprintf(text, sizeof text, s == static_cast<long long>(s) ? "%.0f s" : "%.1f s", s);
  return text;
}
}  // namespace

Logger::Logger(LoggerOptions options, Sink sink, LogClock clock)
    : options_(std::move(options)), sink_(sink ? std::move(sink) : Sink(WriteToStderr)), clock_(std::move(clock)) {}

void Logger::SetProgram(const std::string& program, const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  options_.program = program;
  options_.id = id;
}

void Logger::SetSink(Sink sink) {
  std::lock_guard<std::mutex> lock(mutex_);
  sink_ = sink ? std::move(sink) : Sink(WriteToStderr);
}

void Logger::SetId(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  options_.id = id;
}

void Logger::SetLevel(LogLevel level) {
  std::lock_guard<std::mutex> lock(mutex_);
  options_.level = level;
}

bool Logger::Enabled(LogLevel level) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return level <= options_.level;
}

void Logger::Emit(LogLevel level, const std::string& message) {
  if (level > options_.level) return;
  sink_(LogRecord{clock_.wall(), level, options_.program, options_.id, message});
}

void Logger::Write(LogLevel level, const std::string& message) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (pending_ > 0) FlushLocked(clock_.steady(), false);
  Emit(level, message);
}

void Logger::WriteRepeated(LogLevel level, const std::string& key, const std::string& message) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = clock_.steady();
  if (pending_ > 0) FlushLocked(now, false);
  auto it = repeats_.find(key);
  if (it != repeats_.end() && now - it->second.window_start < options_.repeat_window) {
    Repeats& r = it->second;
    if (r.suppressed++ == 0) ++pending_;
    r.last = message;
    return;
  }
  // A new window (a passed one with nothing suppressed was dropped by the flush, or is replaced here).
  if (repeats_.size() >= options_.max_repeat_keys && it == repeats_.end()) {
    FlushLocked(now, true);
    repeats_.clear();
  }
  repeats_[key] = Repeats{now, level, 0, ""};
  Emit(level, message);
}

void Logger::FlushRepeats(bool all) {
  std::lock_guard<std::mutex> lock(mutex_);
  FlushLocked(clock_.steady(), all);
}

void Logger::FlushLocked(std::chrono::steady_clock::time_point now, bool all) {
  for (auto it = repeats_.begin(); it != repeats_.end();) {
    const bool passed = now - it->second.window_start >= options_.repeat_window;
    if (!passed && !all) {
      ++it;
      continue;
    }
    if (it->second.suppressed > 0) {
      WriteSummary(it->second, now);
      --pending_;
    }
    it = repeats_.erase(it);
  }
}

void Logger::WriteSummary(const Repeats& r, std::chrono::steady_clock::time_point now) {
  // A window flushed early (at exit) covers only the time it was open.
  const auto span = std::min<std::chrono::steady_clock::duration>(now - r.window_start, options_.repeat_window);
  Emit(r.level, r.last + " (repeated " + std::to_string(r.suppressed) + (r.suppressed == 1 ? " time" : " times") +
                    " in the last " + Seconds(span) + ")");
}

Logger& ProcessLog() {
  static Logger logger;
  return logger;
}

}  // namespace vpr
