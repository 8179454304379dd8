// Decision metrics (common/eval/decision_metrics.h) on the AUC worked example of pr_curve_test.cc.
#include "eval/decision_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "testing/test_support.h"

namespace vpr {
namespace {

// Eight queries, query q's only correct reference is q (tolerance 0). The first choice is correct for
// queries 0, 2, 3, 5 (labels 1, 0, 1, 1, 0, 1, 0, 0 with values 0.9 .. 0.3, the worked example).
// Deeper: query 1 has its reference at rank 2, query 4 at rank 6, query 7 at rank 7, query 6 none.
DecisionSamples Example() {
  DecisionSamples s;
  s.name = "margin";
  s.rankings = {{0}, {2, 3, 1}, {2}, {3, 0}, {5, 6, 7, 0, 1, 2, 4}, {5}, {7}, {0, 1, 2, 3, 4, 5, 6, 7}};
  s.values = {0.9, 0.85, 0.8, 0.7, 0.7, 0.6, 0.4, 0.3};
  return s;
}

TEST(DecisionMetrics, WorkedExample) {
  const DecisionMetrics m = EvaluateDecision(Example(), GroundTruth::FromTolerance(8, 8, 0), 0.65);
  EXPECT_EQ(m.name, "margin");
  EXPECT_NEAR(m.auc, 0.7125, 1e-12);  // pr_curve_test.cc: WorkedExampleArea
  EXPECT_DOUBLE_EQ(m.recall_at_1, 4.0 / 8);
  EXPECT_DOUBLE_EQ(m.recall_at_5, 5.0 / 8);   // + query 1
  EXPECT_DOUBLE_EQ(m.recall_at_10, 7.0 / 8);  // + queries 4 and 7
  EXPECT_DOUBLE_EQ(m.recall_at_full_precision, 0.25);
  EXPECT_NEAR(m.max_f1, 0.8, 1e-12);
  EXPECT_DOUBLE_EQ(m.precision, 0.65);
  EXPECT_EQ(m.operating_point.threshold, 0.6);
  EXPECT_EQ(m.operating_point.recall, 1.0);
  EXPECT_EQ(m.curve.size(), 8u);
  EXPECT_EQ(EvaluateDecision(Example(), GroundTruth::FromTolerance(8, 8, 0), 0.99).operating_point.threshold, 0.9);
}

TEST(DecisionMetrics, QueriesWithoutACorrectReference) {
  // Query 1 has no correct reference: it counts as a wrong first choice in the curve, not in Recall@k.
  testing::TempDir dir;
  const GroundTruth gt = GroundTruth::FromFile(dir.Write("gt.txt", "0 1\n"), 2, 3);
  DecisionSamples s{"cosine", {{1}, {2}}, {0.5, 0.9}};
  const DecisionMetrics m = EvaluateDecision(s, gt, 0.99);
  EXPECT_DOUBLE_EQ(m.recall_at_1, 1.0);
  // Curve: (P 1, R 0), 0.9 wrong (P 0, R 0), 0.5 right (P 1/2, R 1): area 0 + 1 * (0 + 1/2) / 2.
  EXPECT_DOUBLE_EQ(m.auc, 0.25);
}

TEST(DecisionMetrics, RefusesInconsistentSamples) {
  const GroundTruth gt = GroundTruth::FromTolerance(8, 8, 0);
  DecisionSamples s = Example();
  s.values.pop_back();
  EXPECT_VPR_ERROR(EvaluateDecision(s, gt, 0.9), "margin", "8 rankings", "7 values");
  s = Example();
  s.rankings[3].clear();
  EXPECT_VPR_ERROR(EvaluateDecision(s, gt, 0.9), "query 3", "no ranked reference");
  s = Example();
  s.values[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_VPR_ERROR(EvaluateDecision(s, gt, 0.9), "non-finite");
}

}  // namespace
}  // namespace vpr
