// Sequence matching (common/decision/sequence_matcher.h) on small score matrices worked out by hand.
#include "decision/sequence_matcher.h"

#include <gtest/gtest.h>

#include <cmath>

#include "testing/test_support.h"

namespace vpr {
namespace {

SequenceOptions Options(int length, float min_speed, float max_speed, float step = 0.05f) {
  SequenceOptions o;
  o.length = length;
  o.min_speed = min_speed;
  o.max_speed = max_speed;
  o.speed_step = step;
  o.margin_window = 1;
  return o;
}

// One source "map", frames 0..9: the given (frame, score) entries, 0 elsewhere.
std::vector<SourceScores> Row(std::initializer_list<std::pair<int, float>> entries) {
  SourceScores s{"map", 0, std::vector<float>(10, 0.f)};
  for (const auto& [frame, score] : entries) s.scores[frame] = score;
  return {s};
}

TEST(SequenceMatcher, SpeedOneFollowsTheDiagonal) {
  SequenceMatcher m(Options(3, 1.f, 1.f));
  // Queries 0, 1, 2 see the places of reference frames 3, 4, 5 (0.6 each); query 2 also scores
  // reference 8 at 0.9, a single-image distractor.
  SequenceResult r = m.Push(0, 0, Row({{3, 0.6f}}));
  EXPECT_TRUE(r.restarted);
  EXPECT_EQ(r.length, 1);
  EXPECT_EQ(r.best.frame, 3);
  EXPECT_FLOAT_EQ(r.best.score, 0.6f);
  EXPECT_FLOAT_EQ(r.margin, 0.6f);  // every end frame outside 2..4 scores 0
  r = m.Push(1, 0, Row({{4, 0.6f}}));
  EXPECT_FALSE(r.restarted);
  EXPECT_EQ(r.length, 2);
  EXPECT_EQ(r.best.frame, 4);
  EXPECT_FLOAT_EQ(r.best.score, 0.6f);
  r = m.Push(2, 0, Row({{5, 0.6f}, {8, 0.9f}}));
  EXPECT_EQ(r.length, 3);
  ASSERT_TRUE(r.valid);
  // End 5: points 3, 4, 5 -> (0.6 + 0.6 + 0.6) / 3 = 0.6. End 8: points 6, 7, 8 -> 0.9 / 3 = 0.3.
  EXPECT_EQ(r.best.source, "map");
  EXPECT_EQ(r.best.frame, 5);
  EXPECT_FLOAT_EQ(r.best.score, 0.6f);
  EXPECT_FLOAT_EQ(r.best.speed, 1.f);
  // Outside 4..6 the best end frame is 8: margin 0.3.
  EXPECT_FLOAT_EQ(r.margin, 0.3f);
  ASSERT_GE(r.top.size(), 3u);
  EXPECT_EQ(r.top[1].frame, 8);
  EXPECT_FLOAT_EQ(r.top[1].score, 0.3f);
  // Every other end frame's points miss the 0.6 entries (end 6: 4, 5, 6 hold 0 for queries 0, 1, 2;
  // end 0 has 1 point of 3 and is not scored): the top is 5, 8, then zeros from frame 1 on.
  EXPECT_FLOAT_EQ(r.top[2].score, 0.f);
  EXPECT_EQ(r.top[2].frame, 1);
}

TEST(SequenceMatcher, EndFramesNeedHalfTheirPoints) {
  SequenceMatcher m(Options(3, 1.f, 1.f));
  m.Push(0, 0, Row({}));
  m.Push(1, 0, Row({}));
  // Query 2 scores only reference 0 (0.9) and 1 (0.3). End 0: points -2, -1 fall before the source:
  // 1 of 3 points, fewer than 2: not scored. End 1: points -1 (none), 0 (q1: 0), 1 (q2: 0.3) -> 0.15.
  const SequenceResult r = m.Push(2, 0, Row({{0, 0.9f}, {1, 0.3f}}));
  EXPECT_EQ(r.best.frame, 1);
  EXPECT_FLOAT_EQ(r.best.score, 0.15f);
  for (const SequenceMatch& t : r.top) EXPECT_NE(t.frame, 0);
}

TEST(SequenceMatcher, TheSpeedSearchFindsAFasterStream) {
  // The query stream moves at 2 reference frames per query frame: queries 0, 1, 2 see references
  // 2, 4, 6 (0.6); query 2 also scores reference 9 at 0.7.
  SequenceMatcher m(Options(3, 1.f, 2.f, 1.f));  // speeds 1 and 2
  m.Push(0, 0, Row({{2, 0.6f}}));
  m.Push(1, 0, Row({{4, 0.6f}}));
  const SequenceResult r = m.Push(2, 0, Row({{6, 0.6f}, {9, 0.7f}}));
  // End 6: speed 2 visits 2, 4, 6 -> 0.6; speed 1 visits 4, 5, 6 -> 0.2. End 9: speed 1 (7, 8, 9) and
  // speed 2 (5, 7, 9) both 0.7 / 3.
  EXPECT_EQ(r.best.frame, 6);
  EXPECT_FLOAT_EQ(r.best.score, 0.6f);
  EXPECT_FLOAT_EQ(r.best.speed, 2.f);
  EXPECT_NEAR(r.margin, 0.6f - 0.7f / 3, 1e-6);
  // At speed 1 only, the diagonal is missed: end 6 scores 0.2, end 9 0.233 wins.
  SequenceMatcher slow(Options(3, 1.f, 1.f));
  slow.Push(0, 0, Row({{2, 0.6f}}));
  slow.Push(1, 0, Row({{4, 0.6f}}));
  EXPECT_EQ(slow.Push(2, 0, Row({{6, 0.6f}, {9, 0.7f}})).best.frame, 9);
}

TEST(SequenceMatcher, SpeedsRoundHalfUp) {
  // Speed 2.5, queries 0, 1, 2 ending at reference 8: offsets round(2.5) = 3 (half up; half to even
  // would give 2) and round(5) = 5, so the points are 3, 5, 8.
  SequenceMatcher m(Options(3, 2.5f, 2.5f));
  m.Push(0, 0, Row({{3, 0.3f}}));
  m.Push(1, 0, Row({{5, 0.6f}}));
  const SequenceResult r = m.Push(2, 0, Row({{8, 0.9f}}));
  EXPECT_EQ(r.best.frame, 8);
  EXPECT_FLOAT_EQ(r.best.score, 0.6f);
  EXPECT_EQ(SequenceOptions{}.Speeds().size(), 10u);  // 0.8, 0.85, ..., 1.25
  EXPECT_DOUBLE_EQ(SequenceOptions{}.Speeds().back(), static_cast<double>(0.8f) + 9 * static_cast<double>(0.05f));
}

TEST(SequenceMatcher, QueryFramesNotRenumberedKeepSpeedOne) {
  // Frames 0, 2, 4 (every other frame skipped, a gap of 2 <= 5): the lines use frame numbers, so
  // speed 1 visits references end - 4, end - 2, end.
  SequenceMatcher m(Options(3, 1.f, 1.f));
  m.Push(0, 0, Row({{1, 0.6f}}));
  m.Push(2, 0, Row({{3, 0.6f}}));
  const SequenceResult r = m.Push(4, 0, Row({{5, 0.6f}, {4, 0.5f}}));
  EXPECT_FALSE(r.restarted);
  EXPECT_EQ(r.best.frame, 5);
  EXPECT_FLOAT_EQ(r.best.score, 0.6f);
}

TEST(SequenceMatcher, GapsRestartTheSequence) {
  SequenceOptions o = Options(3, 1.f, 1.f);
  o.max_frame_gap = 5;
  o.max_time_gap_ns = 100;
  SequenceMatcher m(o);
  m.Push(0, 0, Row({{3, 0.6f}}));
  m.Push(1, 50, Row({{4, 0.6f}}));
  // Frame 10 jumps 9 > 5: a new sequence of one query, which sees only reference 8.
  SequenceResult r = m.Push(10, 60, Row({{8, 0.5f}, {5, 0.4f}}));
  EXPECT_TRUE(r.restarted);
  EXPECT_EQ(r.length, 1);
  EXPECT_EQ(r.best.frame, 8);
  EXPECT_FLOAT_EQ(r.best.score, 0.5f);
  r = m.Push(11, 70, Row({{9, 0.5f}}));
  EXPECT_FALSE(r.restarted);
  EXPECT_EQ(r.length, 2);
  EXPECT_FLOAT_EQ(r.best.score, 0.5f);  // end 9: (0.5 + 0.5) / 2
  // 200 ns after the previous query: a time gap over 100 ns.
  r = m.Push(12, 270, Row({{2, 0.1f}}));
  EXPECT_TRUE(r.restarted);
  EXPECT_EQ(r.length, 1);
  // A frame not after the previous one restarts too.
  EXPECT_TRUE(m.Push(12, 280, Row({{2, 0.1f}})).restarted);
  EXPECT_TRUE(m.Push(3, 290, Row({{2, 0.1f}})).restarted);
  m.Reset();
  EXPECT_TRUE(m.Push(4, 300, Row({{2, 0.1f}})).restarted);
}

TEST(SequenceMatcher, SourcesMissingFramesAndTheMargin) {
  SequenceMatcher m(Options(2, 1.f, 1.f));
  // Source "a" frames 0..4; source "b" frames 100..104 with frame 101 missing (NaN).
  auto scores = [](float a3, float b102, float b101) {
    SourceScores a{"a", 0, {0.f, 0.f, 0.f, a3, 0.f}};
    SourceScores b{"b", 100, {0.f, b101, b102, 0.f, 0.f}};
    return std::vector<SourceScores>{a, b};
  };
  m.Push(0, 0, scores(0.5f, 0.f, NAN));
  const SequenceResult r = m.Push(1, 0, scores(0.f, 0.8f, NAN));
  // b/102: points b/101 (missing) and b/102 -> 0.8 over 1 point (1 of 2 is enough). a/4: a/3 0.5 and
  // a/4 0 -> 0.25. b/101 is no end frame (no reference there).
  EXPECT_EQ(r.best.source, "b");
  EXPECT_EQ(r.best.frame, 102);
  EXPECT_FLOAT_EQ(r.best.score, 0.8f);
  // Other sources are outside the neighbourhood even at the same frame distance: margin 0.8 - 0.25.
  EXPECT_FLOAT_EQ(r.margin, 0.8f - 0.25f);
  for (const SequenceMatch& t : r.top) EXPECT_FALSE(t.source == "b" && t.frame == 101);
  EXPECT_VPR_ERROR(m.Push(2, 0, {SourceScores{"a", 0, {0.f}}, SourceScores{"a", 5, {0.f}}}), "'a'", "twice");
}

TEST(SequenceMatcher, NoReferencesNoResult) {
  SequenceMatcher m(Options(3, 1.f, 1.f));
  EXPECT_FALSE(m.Push(0, 0, {}).valid);
  EXPECT_FALSE(m.Push(1, 0, {SourceScores{"a", 0, {NAN, NAN}}}).valid);
}

TEST(SequenceMatcher, RefusesBadOptions) {
  EXPECT_VPR_ERROR(SequenceMatcher(Options(0, 1.f, 1.f)), "length", "0");
  EXPECT_VPR_ERROR(SequenceMatcher(Options(3, 1.2f, 1.f)), "speeds", "1.2");
  EXPECT_VPR_ERROR(SequenceMatcher(Options(3, 0.8f, 1.2f, 0.f)), "step");
  EXPECT_VPR_ERROR(SequenceMatcher(Options(3, 0.1f, 100.f, 0.01f)), "more than 1000 speeds");
  SequenceOptions o = Options(3, 1.f, 1.f);
  o.max_frame_gap = 0;
  EXPECT_VPR_ERROR(SequenceMatcher{o}, "frame gap", "0");
}

TEST(SequenceMatcher, SpeedRangesFromText) {
  SequenceOptions o;
  ParseSpeedRange("0.9:1.1", &o);
  EXPECT_FLOAT_EQ(o.min_speed, 0.9f);
  EXPECT_FLOAT_EQ(o.max_speed, 1.1f);
  EXPECT_FLOAT_EQ(o.speed_step, 0.05f);  // kept
  ParseSpeedRange("1:2:0.5", &o);
  EXPECT_EQ(o.Speeds(), (std::vector<double>{1.0, 1.5, 2.0}));
  EXPECT_VPR_ERROR(ParseSpeedRange("1:x", &o), "speeds '1:x'", "'x' is not a number");
  EXPECT_VPR_ERROR(ParseSpeedRange("1", &o), "expected MIN:MAX or MIN:MAX:STEP");
  EXPECT_VPR_ERROR(ParseSpeedRange("1:2:3:4", &o), "expected MIN:MAX");
  EXPECT_VPR_ERROR(ParseSpeedRange("1.0x:2", &o), "'1.0x' is not a number");
}

}  // namespace
}  // namespace vpr
