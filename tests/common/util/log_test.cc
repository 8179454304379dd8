// Log lines (common/util/log.h): the format, levels, and the rate limiting of repeated events, on an
// injected clock.
#include "util/log.h"

#include <gtest/gtest.h>

#include "testing/test_support.h"

namespace vpr {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

TEST(LogLine, IsoTimeProgramIdLevelMessage) {
  // 2025-03-01T12:34:56.789Z: 1740832496 s since the epoch (date -u -d @1740832496).
  const auto t = std::chrono::system_clock::time_point(seconds(1740832496) + milliseconds(789));
  EXPECT_EQ(FormatLogLine({t, LogLevel::kWarn, "vpr-matcher", "m1", "rejected source 'a'"}),
            "2025-03-01T12:34:56.789Z vpr-matcher[m1] warn: rejected source 'a'");
  EXPECT_EQ(FormatLogLine({std::chrono::system_clock::time_point(), LogLevel::kInfo, "vpr", "", "ready"}),
            "1970-01-01T00:00:00.000Z vpr info: ready");
}

TEST(LogLevel, ParsesItsNamesOnly) {
  EXPECT_EQ(ParseLogLevel("debug"), LogLevel::kDebug);
  EXPECT_EQ(ParseLogLevel("error"), LogLevel::kError);
  EXPECT_STREQ(ToString(LogLevel::kWarn), "warn");
  EXPECT_VPR_ERROR(ParseLogLevel("verbose"), "'verbose'", "error, warn, info, debug");
}

// A logger writing "level: message" into `lines`, at steady time `now`.
struct TestLog {
  std::vector<std::string> lines;
  std::chrono::steady_clock::time_point now;
  Logger log{{"prog", "id", LogLevel::kInfo, seconds(10)},
             [this](const LogRecord& r) { lines.push_back(std::string(ToString(r.level)) + ": " + r.message); },
             {[] { return std::chrono::system_clock::time_point(); }, [this] { return now; }}};
};

TEST(Logger, DropsLinesBelowItsLevel) {
  TestLog t;
  t.log.Write(LogLevel::kDebug, "hidden");
  t.log.Write(LogLevel::kError, "shown");
  t.log.SetLevel(LogLevel::kError);
  t.log.Write(LogLevel::kWarn, "hidden too");
  EXPECT_FALSE(t.log.Enabled(LogLevel::kInfo));
  t.log.SetLevel(LogLevel::kDebug);
  t.log.Write(LogLevel::kDebug, "now shown");
  EXPECT_EQ(t.lines, (std::vector<std::string>{"error: shown", "debug: now shown"}));
}

TEST(Logger, RepeatsOfAKeyAreCountedPerWindow) {
  TestLog t;
  // 524 events of one key within 10 s, and another key in between.
  for (int i = 0; i < 524; ++i) {
    t.log.WriteRepeated(LogLevel::kWarn, "client-a|bad", "bad sample " + std::to_string(i));
    if (i == 5) t.log.WriteRepeated(LogLevel::kWarn, "client-b|bad", "other client");
    t.now += milliseconds(10);  // the last at 5.23 s
  }
  EXPECT_EQ(t.lines, (std::vector<std::string>{"warn: bad sample 0", "warn: other client"}));
  // Not yet 10 s after the first: still counting.
  t.now = std::chrono::steady_clock::time_point(milliseconds(9999));
  t.log.FlushRepeats();
  EXPECT_EQ(t.lines.size(), 2u);
  // At 10 s the window has passed: one line with the count, naming the last event.
  t.now = std::chrono::steady_clock::time_point(seconds(10));
  t.log.Write(LogLevel::kInfo, "something else");  // any line flushes passed windows first
  ASSERT_EQ(t.lines.size(), 4u);
  EXPECT_EQ(t.lines[2], "warn: bad sample 523 (repeated 523 times in the last 10 s)");
  EXPECT_EQ(t.lines[3], "info: something else");
  // client-b had no repeats: no count line. A new event of key a opens a new window, written at once.
  t.log.WriteRepeated(LogLevel::kWarn, "client-a|bad", "bad sample again");
  EXPECT_EQ(t.lines.back(), "warn: bad sample again");
  EXPECT_EQ(t.lines.size(), 5u);
}

TEST(Logger, FlushAllWritesOpenWindowsWithTheirSpan) {
  TestLog t;
  t.log.WriteRepeated(LogLevel::kWarn, "k", "first");
  t.now += milliseconds(1500);
  t.log.WriteRepeated(LogLevel::kWarn, "k", "second");
  t.now += milliseconds(1000);
  t.log.WriteRepeated(LogLevel::kWarn, "k", "third");
  t.log.FlushRepeats(/*all=*/true);  // at exit: 2.5 s into the window
  EXPECT_EQ(t.lines, (std::vector<std::string>{"warn: first", "warn: third (repeated 2 times in the last 2.5 s)"}));
  t.log.FlushRepeats(true);  // nothing pending any more
  EXPECT_EQ(t.lines.size(), 2u);
}

TEST(Logger, RepeatedLinesBelowTheLevelAreNotCountedAsWritten) {
  TestLog t;
  t.log.SetLevel(LogLevel::kError);
  t.log.WriteRepeated(LogLevel::kWarn, "k", "w1");
  t.log.WriteRepeated(LogLevel::kWarn, "k", "w2");
  t.now += seconds(11);
  t.log.FlushRepeats(true);
  EXPECT_TRUE(t.lines.empty());
}

}  // namespace
}  // namespace vpr
