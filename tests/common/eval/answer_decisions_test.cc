// The decision variables of a matcher's answers, from hand-made answer records: the cosine
// ranking re-sorted from the matches, the final ranking as answered, the sequence's one frame.
#include "eval/answer_decisions.h"

#include <gtest/gtest.h>

#include "testing/test_support.h"

namespace vpr {
namespace {

AnswerMatchRecord MatchAt(int64_t frame, double score, double cosine) {
  AnswerMatchRecord m;
  m.frame = frame;
  m.score = score;
  m.cosine = cosine;
  return m;
}

TEST(AnswerDecisions, RebuildsEveryVariableFromTheAnswers) {
  std::vector<AnswerRecord> a(2);
  // Query 0: re-ranking put frame 7 (cosine 0.3) above frame 2 (cosine 0.4); frames 5 and 2 tie on cosine.
  a[0].frame = 0;
  a[0].matches = {MatchAt(7, 0.9, 0.3), MatchAt(5, 0.5, 0.4), MatchAt(2, 0.45, 0.4)};
  a[0].margin = 0.4;
  a[0].reranked = true;
  a[0].sequence_valid = true;
  a[0].sequence_reference_frame = 6;
  a[0].sequence_score = 0.35;
  a[0].sequence_margin = 0.05;
  a[1].frame = 1;
  a[1].matches = {MatchAt(3, 0.2, 0.2)};
  a[1].margin = 0.2;
  a[1].sequence_valid = true;
  a[1].sequence_reference_frame = 3;
  a[1].sequence_score = 0.2;
  a[1].sequence_margin = 0.01;
  const std::vector<DecisionSamples> s = AnswerDecisionSamples(a, "a.csv");
  ASSERT_EQ(s.size(), 5u);
  EXPECT_EQ(s[0].name, "cosine");
  EXPECT_EQ(s[0].rankings[0], (std::vector<int>{2, 5, 7}));  // 0.4 (lower frame first), 0.4, 0.3
  EXPECT_EQ(s[0].values, (std::vector<double>{0.4, 0.2}));
  EXPECT_EQ(s[1].name, "reranked");
  EXPECT_EQ(s[1].rankings[0], (std::vector<int>{7, 5, 2}));
  EXPECT_EQ(s[1].values, (std::vector<double>{0.9, 0.2}));
  EXPECT_EQ(s[2].name, "margin");
  EXPECT_EQ(s[2].rankings[1], (std::vector<int>{3}));
  EXPECT_EQ(s[2].values, (std::vector<double>{0.4, 0.2}));
  EXPECT_EQ(s[3].name, "sequence");
  EXPECT_EQ(s[3].rankings[0], (std::vector<int>{6}));
  EXPECT_EQ(s[3].values, (std::vector<double>{0.35, 0.2}));
  EXPECT_EQ(s[4].name, "sequence-margin");
  EXPECT_EQ(s[4].values, (std::vector<double>{0.05, 0.01}));

  // No answer re-ranked, none with a sequence: cosine and margin only.
  for (AnswerRecord& r : a) r.reranked = r.sequence_valid = false;
  const std::vector<DecisionSamples> plain = AnswerDecisionSamples(a, "a.csv");
  ASSERT_EQ(plain.size(), 2u);
  EXPECT_EQ(plain[1].name, "margin");
  // One answer with a sequence and one without cannot be scored together.
  a[1].sequence_valid = true;
  EXPECT_VPR_ERROR(AnswerDecisionSamples(a, "a.csv"), "answers file 'a.csv': query frame 0 has no sequence result");
}

}  // namespace
}  // namespace vpr
