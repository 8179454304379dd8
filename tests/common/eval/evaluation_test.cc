// Ranking and metrics (common/eval/evaluation.h) on a hand-made score matrix.
#include "eval/evaluation.h"

#include <gtest/gtest.h>

#include "testing/test_support.h"

namespace vpr {
namespace {

// 4 queries x 7 references; ground truth |r - q| <= 0 (query q's only correct reference is q).
//   q0: 0.9 0.9 0.1 0.2 0.3 0.4 0.5   -> order 0,1 (tie: lower index first),6,5,4,3,2; correct 0 at rank 0
//   q1: .95 0.8 0.7 0.6 0.5 0.4 0.3   -> order 0..6; correct 1 at rank 1
//   q2: 0.6 0.6 0.1 0.6 0.6 0.6 0.6   -> order 0,1,3,4,5,6,2; correct 2 at rank 6
//   q3: 0.1 0.2 0.3 0.4 0.5 0.6 0.7   -> order 6,5,4,3,2,1,0; correct 3 at rank 3
const std::vector<double> kScores = {
    0.9,  0.9, 0.1, 0.2, 0.3, 0.4, 0.5,  //
    0.95, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3,  //
    0.6,  0.6, 0.1, 0.6, 0.6, 0.6, 0.6,  //
    0.1,  0.2, 0.3, 0.4, 0.5, 0.6, 0.7,  //
};

TEST(Evaluation, RankingWithTiesToLowerIndex) {
  const EvaluationResult r = EvaluateScores(kScores, 4, 7, GroundTruth::FromTolerance(4, 7, 0), 3);
  ASSERT_EQ(r.queries.size(), 4u);
  EXPECT_EQ(r.queries[0].top, (std::vector<int>{0, 1, 6}));
  EXPECT_EQ(r.queries[0].top_scores, (std::vector<double>{0.9, 0.9, 0.5}));
  EXPECT_EQ(r.queries[1].top, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(r.queries[2].top, (std::vector<int>{0, 1, 3}));
  EXPECT_EQ(r.queries[3].top, (std::vector<int>{6, 5, 4}));
  EXPECT_EQ(r.queries[3].top_scores, (std::vector<double>{0.7, 0.6, 0.5}));
  const bool best[] = {true, false, false, false};
  const int rank[] = {0, 1, 6, 3};
  for (int q = 0; q < 4; ++q) {
    EXPECT_EQ(r.queries[q].best_correct, best[q]) << "query " << q;
    EXPECT_EQ(r.queries[q].first_correct_rank, rank[q]) << "query " << q;
  }
}

TEST(Evaluation, RecallAndArea) {
  // Recall@1: q0 -> 1/4. Recall@5: ranks 0, 1, 3 < 5 -> 3/4. Recall@10: all four ranks < 10 -> 1.
  // AUC: labels (1,0,0,0), best scores (0.9, 0.95, 0.6, 0.7); descending: 0.95(0) 0.9(1) 0.7(0) 0.6(0)
  //   -> points (1,0) (0,0) (1/2,1) (1/3,1) (1/4,1); area = 1 * (0 + 1/2) / 2 = 0.25.
  const EvaluationResult r = EvaluateScores(kScores, 4, 7, GroundTruth::FromTolerance(4, 7, 0));
  EXPECT_EQ(r.queries_with_ground_truth, 4);
  EXPECT_DOUBLE_EQ(r.recall_at_1, 0.25);
  EXPECT_DOUBLE_EQ(r.recall_at_5, 0.75);
  EXPECT_DOUBLE_EQ(r.recall_at_10, 1.0);
  EXPECT_NEAR(r.auc, 0.25, 1e-12);
  ASSERT_EQ(r.curve.size(), 5u);
  EXPECT_EQ(r.curve[1].threshold, 0.95);
  EXPECT_EQ(r.curve[1].precision, 0.0);
  EXPECT_EQ(r.curve[2].precision, 0.5);
  EXPECT_EQ(r.curve[2].recall, 1.0);
  EXPECT_EQ(r.queries[0].top.size(), 7u);  // top_k 10 > 7 references: all of them
}

TEST(Evaluation, QueriesWithoutGroundTruthLeaveRecallDenominator) {
  // Ground truth file lists q0, q1, q3 only: recall over 3 queries. R@1 = 1/3, R@5 = 3/3.
  testing::TempDir dir;
  const std::string path = dir.Write("gt.txt", "0 0\n1 1\n3 3\n");
  const EvaluationResult r = EvaluateScores(kScores, 4, 7, GroundTruth::FromFile(path, 4, 7));
  EXPECT_EQ(r.queries_with_ground_truth, 3);
  EXPECT_DOUBLE_EQ(r.recall_at_1, 1.0 / 3);
  EXPECT_DOUBLE_EQ(r.recall_at_5, 1.0);
  EXPECT_EQ(r.queries[2].first_correct_rank, -1);
  EXPECT_FALSE(r.queries[2].best_correct);
}

TEST(Evaluation, EvaluateScoresDescriptors) {
  // Queries and references with V = 2, K = 1 (dense values shown):
  //   q0 = [1, 0], q1 = [0, 1];   r0 = [0.6, 0.8] (words 0,1), r1 = [1, 0] (word 0), r2 = [0, 1] (word 1)
  // Scores: q0 -> 0.6, 1, 0 (best r1); q1 -> 0.8, 0, 1 (best r2).
  auto make = [](std::vector<WordId> w, std::vector<float> v) {
    VladDescriptor d;
    d.V = 2, d.K = 1, d.words = std::move(w), d.values = std::move(v);
    return d;
  };
  const std::vector<VladDescriptor> q = {make({0}, {1}), make({1}, {1})};
  const std::vector<VladDescriptor> ref = {make({0, 1}, {0.6f, 0.8f}), make({0}, {1}), make({1}, {1})};
  const EvaluationResult r = Evaluate(q, ref, GroundTruth::FromTolerance(2, 3, 0));
  EXPECT_EQ(r.queries[0].top, (std::vector<int>{1, 0, 2}));
  EXPECT_EQ(r.queries[1].top, (std::vector<int>{2, 0, 1}));
  EXPECT_NEAR(r.queries[1].top_scores[1], 0.8, 1e-7);
  EXPECT_EQ(r.queries[0].first_correct_rank, 1);  // r0 at rank 1
  EXPECT_EQ(r.queries[1].first_correct_rank, 2);  // r1 last
}

TEST(Evaluation, RejectsInconsistentInput) {
  const GroundTruth gt = GroundTruth::FromTolerance(4, 7, 0);
  EXPECT_VPR_ERROR(EvaluateScores(kScores, 4, 6, gt), "size mismatch");
  EXPECT_VPR_ERROR(EvaluateScores(kScores, 4, 7, GroundTruth::FromTolerance(3, 7, 0)), "3 queries");
  EXPECT_VPR_ERROR(EvaluateScores(kScores, 4, 7, gt, 0), "top_k");
  EXPECT_VPR_ERROR(EvaluateScores({}, 0, 7, gt), "at least one");
}

}  // namespace
}  // namespace vpr
