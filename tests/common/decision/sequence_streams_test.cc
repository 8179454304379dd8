// Per-source sequence streams for concurrent deciders (common/decision/sequence_streams.h): pushes
// happen in ticket order whatever the threads do, a dropped ticket passes its turn on, a failed push
// too, and the least recently used idle stream is forgotten beyond the limit.
#include "decision/sequence_streams.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <optional>
#include <thread>

#include "testing/test_support.h"

namespace vpr {
namespace {

SequenceOptions Options() {
  SequenceOptions o;
  o.length = 4;
  o.max_frame_gap = 1;
  return o;
}

// One reference frame, so every push gives a valid result; what is checked is the history length.
std::vector<SourceScores> Row() { return {SourceScores{"map", 0, {0.5f}}}; }

TEST(SequenceStreams, PushesInTicketOrderWhateverTheThreads) {
  SequenceStreams streams(Options(), 8);
  // Frames 0..7 of one stream (gap 1: each continues the last). Pushed out of order they would
  // restart (a frame not after the previous one); in ticket order the lengths are 1, 2, 3, 4, 4...
  std::vector<SequenceStreams::Ticket> tickets;
  for (int f = 0; f < 8; ++f) tickets.push_back(streams.Admit("robot"));
  std::vector<SequenceResult> results(8);
  std::vector<std::thread> threads;
  for (int f = 7; f >= 0; --f)
    threads.emplace_back([&, f] { results[f] = streams.Push(tickets[f], f, 0, Row()); });
  for (std::thread& t : threads) t.join();
  for (int f = 0; f < 8; ++f) {
    EXPECT_EQ(results[f].length, std::min(f + 1, 4)) << "frame " << f;
    EXPECT_EQ(results[f].restarted, f == 0) << "frame " << f;
  }
}

TEST(SequenceStreams, ADroppedTicketPassesItsTurnOn) {
  SequenceStreams streams(Options(), 8);
  SequenceStreams::Ticket t0 = streams.Admit("robot");
  std::optional<SequenceStreams::Ticket> t1 = streams.Admit("robot");
  SequenceStreams::Ticket t2 = streams.Admit("robot");
  EXPECT_EQ(streams.Push(t0, 0, 0, Row()).length, 1);
  std::atomic<bool> pushed{false};
  std::thread later([&] {
    // Frame 2 after frame 0 is a gap of 2 > 1: a restart, but it must not wait for t1 forever.
    EXPECT_TRUE(streams.Push(t2, 2, 0, Row()).restarted);
    pushed = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // t2 is waiting for t1's turn
  EXPECT_FALSE(pushed);
  t1.reset();  // dropped unpushed
  later.join();
  EXPECT_TRUE(pushed);
  // A ticket dropped before its turn comes is skipped when it does.
  SequenceStreams::Ticket t3 = streams.Admit("robot");
  { SequenceStreams::Ticket t4 = streams.Admit("robot"); }
  SequenceStreams::Ticket t5 = streams.Admit("robot");
  EXPECT_EQ(streams.Push(t3, 3, 0, Row()).length, 2);
  EXPECT_EQ(streams.Push(t5, 4, 0, Row()).length, 3);
}

TEST(SequenceStreams, AFailedPushStillEndsItsTurn) {
  SequenceStreams streams(Options(), 8);
  SequenceStreams::Ticket t0 = streams.Admit("robot");
  SequenceStreams::Ticket t1 = streams.Admit("robot");
  EXPECT_VPR_ERROR(streams.Push(t0, 0, 0, {SourceScores{"map", 0, {0.f}}, SourceScores{"map", 1, {0.f}}}),
                   "listed twice");
  EXPECT_EQ(streams.Push(t1, 1, 0, Row()).length, 1);  // the failed query left no history
  EXPECT_VPR_ERROR(streams.Push(t1, 2, 0, Row()), "without a ticket");  // used up
}

TEST(SequenceStreams, TheLeastRecentlyUsedIdleStreamIsForgotten) {
  SequenceStreams streams(Options(), 2);
  auto push = [&](const std::string& source, int64_t frame) {
    SequenceStreams::Ticket t = streams.Admit(source);
    return streams.Push(t, frame, 0, Row());
  };
  push("a", 0);
  push("b", 0);
  EXPECT_EQ(push("a", 1).length, 2);  // a is now the more recent
  push("c", 0);                       // forgets b
  EXPECT_EQ(streams.streams(), 2u);
  EXPECT_EQ(push("a", 2).length, 3);
  EXPECT_TRUE(push("b", 1).restarted);  // b starts over (and forgets c)
  // A stream with a query in flight is never forgotten: then the limit is exceeded for a while.
  SequenceStreams::Ticket busy_a = streams.Admit("a");
  SequenceStreams::Ticket busy_b = streams.Admit("b");
  push("d", 0);
  EXPECT_EQ(streams.streams(), 3u);
  EXPECT_EQ(streams.Push(busy_a, 3, 0, Row()).length, 4);
  EXPECT_EQ(streams.Push(busy_b, 2, 0, Row()).length, 2);
  EXPECT_VPR_ERROR(SequenceStreams(Options(), 0), "at least one query stream");
}

}  // namespace
}  // namespace vpr
