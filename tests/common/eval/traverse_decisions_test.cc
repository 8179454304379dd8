// The offline decision run (common/eval/traverse_decisions.h: a database of the references and the
// matcher's QueryDecider) on a 3 x 4 score matrix worked by hand. The descriptors make the matrix
// exact: one word of K = 4, reference r is the unit vector e_r and query q holds its row of scores,
// so their dot product is one product by 1 plus zeros.
#include "eval/traverse_decisions.h"

#include <gtest/gtest.h>

#include "testing/hand_signature.h"
#include "testing/test_support.h"

namespace vpr {
namespace {

// Queries 0..2 against references 0..3.
const std::vector<std::vector<float>> kScores = {{0.9f, 0.1f, 0.2f, 0.8f},   //
                                                 {0.1f, 0.7f, 0.3f, 0.75f},  //
                                                 {0.2f, 0.3f, 0.6f, 0.5f}};

VladDescriptor OneWord(std::vector<float> values) {
  VladDescriptor d;
  d.V = 1;
  d.K = 4;
  d.words = {0};
  d.values = std::move(values);
  return d;
}

std::vector<VladDescriptor> Queries() {
  std::vector<VladDescriptor> q;
  for (const std::vector<float>& row : kScores) q.push_back(OneWord(row));
  return q;
}

std::vector<VladDescriptor> References() {
  std::vector<VladDescriptor> r;
  for (int i = 0; i < 4; ++i) {
    std::vector<float> unit(4, 0.f);
    unit[i] = 1.f;
    r.push_back(OneWord(unit));
  }
  return r;
}

std::vector<QueryDecision> Decide(const std::vector<RegionSignature>& qs, const std::vector<RegionSignature>& rs,
                                  const std::vector<bool>& kept, const TraverseDecisionOptions& options) {
  return DecideTraverse(Queries(), qs, References(), rs, kept, options);
}

TraverseDecisionOptions Options() {
  TraverseDecisionOptions o;
  o.single.candidates = 3;
  o.single.weight = 0.5f;
  o.single.tolerance = 1.f;
  o.single.margin.window = 1;
  o.sequence = true;
  o.sequence_options.length = 2;
  o.sequence_options.min_speed = o.sequence_options.max_speed = 1.f;
  o.sequence_options.margin_window = 1;
  return o;
}

TEST(TraverseDecisions, CosineMarginAndSequence) {
  const std::vector<QueryDecision> d = Decide({}, {}, {}, Options());
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0].cosine_ranking, (std::vector<int>{0, 3, 2, 1}));
  EXPECT_FLOAT_EQ(d[0].best_cosine, 0.9f);
  // No signatures: scores stay cosines. Query 0: best 0, neighbour 1 (W = 1), runner-up 3 (0.8).
  EXPECT_FALSE(d[0].single.reranked);
  EXPECT_NEAR(d[0].single.margin, 0.1f, 1e-6);
  // Query 1: best 3 (0.75), 2 is its neighbour, runner-up 1 (0.7). Query 2: best 2, 1 and 3 are
  // neighbours and 0 is not in the list of 3: margin = the best score.
  EXPECT_NEAR(d[1].single.margin, 0.05f, 1e-6);
  EXPECT_NEAR(d[2].single.margin, 0.6f, 1e-6);
  // Sequences of 2, speed 1 (end r: query before at r - 1):
  //   query 0 alone: best 0 (0.9), runner-up 3 (0.8);
  //   query 1: end 1 = (0.9 + 0.7) / 2 = 0.8, end 3 = (0.2 + 0.75) / 2 = 0.475 (outside 0..2);
  //   query 2: end 2 = (0.7 + 0.6) / 2 = 0.65, end 0 = 0.2 alone (its point before is off the map).
  EXPECT_EQ(d[0].sequence.best.frame, 0);
  EXPECT_NEAR(d[0].sequence.margin, 0.1f, 1e-6);
  EXPECT_EQ(d[1].sequence.best.frame, 1);
  EXPECT_FLOAT_EQ(d[1].sequence.best.score, 0.8f);
  EXPECT_NEAR(d[1].sequence.margin, 0.325f, 1e-6);
  EXPECT_EQ(d[2].sequence.best.frame, 2);
  EXPECT_FLOAT_EQ(d[2].sequence.best.score, 0.65f);
  EXPECT_NEAR(d[2].sequence.margin, 0.45f, 1e-6);
  EXPECT_EQ(d[2].sequence.length, 2);
}

TEST(TraverseDecisions, LeftOutReferencesAreNotInTheMap) {
  // Reference 1 left out. Query 1: list 3, 2, 0; runner-up outside 2..4 is 0 (0.1). Sequence: end 1
  // does not exist; end 2's point before (reference 1) is missing, so it is 0.3 alone; end 3 wins.
  const std::vector<QueryDecision> d = Decide({}, {}, {true, false, true, true}, Options());
  EXPECT_EQ(d[1].cosine_ranking, (std::vector<int>{3, 2, 0}));
  EXPECT_NEAR(d[1].single.margin, 0.65f, 1e-6);
  EXPECT_EQ(d[1].sequence.best.frame, 3);
  EXPECT_FLOAT_EQ(d[1].sequence.best.score, 0.475f);
  EXPECT_NEAR(d[1].sequence.margin, 0.375f, 1e-6);
  for (const SequenceMatch& m : d[1].sequence.top) EXPECT_NE(m.frame, 1);
  EXPECT_VPR_ERROR(Decide({}, {}, {false, false, false, false}, Options()), "every reference");
}

TEST(TraverseDecisions, RerankingAndTheDecisionVariables) {
  // Every query has the hand query's signature; references: none, the hand reference (4 inliers),
  // the query's own (6 inliers), none. Weight 0.5 over 6 query regions.
  const RegionSignature q = testing::HandQuery(), r = testing::HandReference();
  const std::vector<QueryDecision> d =
      Decide({q, q, q}, {RegionSignature{}, r, q, RegionSignature{}}, {}, Options());
  // Query 2: list 2 (0.6 + 0.5 = 1.1), 3 (0.5, no signature), 1 (0.3 + 0.5 * 4/6 = 0.633).
  ASSERT_TRUE(d[2].single.reranked);
  EXPECT_EQ(d[2].single.candidates[0].id, 2u);
  EXPECT_FLOAT_EQ(d[2].single.candidates[0].score, 1.1f);
  EXPECT_EQ(d[2].single.candidates[1].id, 1u);
  EXPECT_NEAR(d[2].single.candidates[1].score, 0.3f + 0.5f * 4 / 6, 1e-6);
  EXPECT_EQ(d[2].single.candidates[2].id, 3u);
  EXPECT_EQ(d[2].single.candidates[2].inliers, -1);

  const std::vector<DecisionSamples> s = DecisionSamplesOf(d, Options());
  ASSERT_EQ(s.size(), 5u);
  const char* names[] = {"cosine", "reranked", "margin", "sequence", "sequence-margin"};
  for (size_t i = 0; i < 5; ++i) EXPECT_EQ(s[i].name, names[i]);
  EXPECT_EQ(s[0].rankings[2], (std::vector<int>{2, 3, 1, 0}));
  EXPECT_FLOAT_EQ(static_cast<float>(s[0].values[2]), 0.6f);
  EXPECT_EQ(s[1].rankings[2], (std::vector<int>{2, 1, 3, 0}));  // the list, then reference 0 by cosine
  EXPECT_FLOAT_EQ(static_cast<float>(s[1].values[2]), 1.1f);
  EXPECT_EQ(s[2].rankings[2], s[1].rankings[2]);
  EXPECT_FLOAT_EQ(static_cast<float>(s[2].values[2]), d[2].single.margin);
  EXPECT_EQ(s[3].rankings[1].front(), 1);
  EXPECT_FLOAT_EQ(static_cast<float>(s[3].values[1]), 0.8f);
  EXPECT_FLOAT_EQ(static_cast<float>(s[4].values[1]), d[1].sequence.margin);
  // Without re-ranking and sequences: cosine and margin only.
  TraverseDecisionOptions plain = Options();
  plain.single.rerank = false;
  plain.sequence = false;
  const std::vector<DecisionSamples> p = DecisionSamplesOf(Decide({}, {}, {}, plain), plain);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].name, "cosine");
  EXPECT_EQ(p[1].name, "margin");
}

}  // namespace
}  // namespace vpr
