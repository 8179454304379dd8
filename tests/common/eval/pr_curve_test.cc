// The paper's precision-recall curve and AUC (common/eval/pr_curve.h), on examples worked out by hand.
#include "eval/pr_curve.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "testing/test_support.h"

namespace vpr {
namespace {

const std::vector<int> kLabels = {1, 0, 1, 1, 0, 1, 0, 0};
const std::vector<double> kScores = {0.9, 0.85, 0.8, 0.7, 0.7, 0.6, 0.4, 0.3};

void ExpectPoint(const PrPoint& p, double threshold, double precision, double recall) {
  EXPECT_EQ(p.threshold, threshold);
  EXPECT_NEAR(p.precision, precision, 1e-15);
  EXPECT_NEAR(p.recall, recall, 1e-15);
}

TEST(PrCurve, WorkedExampleCurve) {
  // 4 positives. Thresholds in descending order (the two 0.7 samples, one positive and one negative, enter
  // together):
  //   +inf: (P 1,   R 0)      prepended
  //   0.9 : TP 1 FP 0 -> (1,   1/4)
  //   0.85: TP 1 FP 1 -> (1/2, 1/4)
  //   0.8 : TP 2 FP 1 -> (2/3, 2/4)
  //   0.7 : TP 3 FP 2 -> (3/5, 3/4)
  //   0.6 : TP 4 FP 2 -> (4/6, 1)
  //   0.4 : TP 4 FP 3 -> (4/7, 1)
  //   0.3 : TP 4 FP 4 -> (4/8, 1)
  const std::vector<PrPoint> c = PrecisionRecallCurve(kLabels, kScores);
  ASSERT_EQ(c.size(), 8u);
  ExpectPoint(c[0], std::numeric_limits<double>::infinity(), 1, 0);
  ExpectPoint(c[1], 0.9, 1, 0.25);
  ExpectPoint(c[2], 0.85, 0.5, 0.25);
  ExpectPoint(c[3], 0.8, 2.0 / 3, 0.5);
  ExpectPoint(c[4], 0.7, 3.0 / 5, 0.75);
  ExpectPoint(c[5], 0.6, 4.0 / 6, 1);
  ExpectPoint(c[6], 0.4, 4.0 / 7, 1);
  ExpectPoint(c[7], 0.3, 0.5, 1);
}

TEST(PrCurve, WorkedExampleArea) {
  // Trapezoids over recall: 0.25*(1+1)/2 + 0 + 0.25*(1/2+2/3)/2 + 0.25*(2/3+3/5)/2 + 0.25*(3/5+2/3)/2 + 0 + 0
  //   = 0.25 + 7/48 + 19/120 + 19/120 = 0.7125.
  // (Letting the tied 0.7 samples enter one at a time would add a point and change the area.)
  EXPECT_NEAR(AreaUnderPr(PrecisionRecallCurve(kLabels, kScores)), 0.7125, 1e-12);
}

TEST(PrCurve, WorkedExampleRecallAtFullPrecision) {
  // Precision is 1 at (R 0) and (R 1/4, threshold 0.9) only: R@100P = 1/4.
  EXPECT_DOUBLE_EQ(RecallAtFullPrecision(PrecisionRecallCurve(kLabels, kScores)), 0.25);
  // The first sample wrong: precision 1 only at the prepended point.
  EXPECT_EQ(RecallAtFullPrecision(PrecisionRecallCurve({0, 1}, {0.9, 0.5})), 0.0);
}

TEST(PrCurve, WorkedExampleMaxF1) {
  // F1 = 2PR/(P+R) at the points above: 0.4, 1/3, 4/7, 2/3, 0.8 (P 2/3, R 1, threshold 0.6), 8/11, 2/3.
  EXPECT_NEAR(MaxF1(PrecisionRecallCurve(kLabels, kScores)), 0.8, 1e-12);
  EXPECT_EQ(MaxF1(PrecisionRecallCurve({0, 0}, {0.9, 0.5})), 0.0);
}

TEST(PrCurve, WorkedExampleThresholdForPrecision) {
  const std::vector<PrPoint> c = PrecisionRecallCurve(kLabels, kScores);
  // Precision >= 0.99: only the 0.9 point (R 1/4) besides the prepended one.
  ExpectPoint(PointAtPrecision(c, 0.99), 0.9, 1, 0.25);
  // >= 0.7: still only 0.9 (2/3 and 3/5 fall short).
  ExpectPoint(PointAtPrecision(c, 0.7), 0.9, 1, 0.25);
  // >= 0.65: 0.8 (2/3, R 1/2) and 0.6 (2/3, R 1) qualify; the larger recall wins.
  ExpectPoint(PointAtPrecision(c, 0.65), 0.6, 4.0 / 6, 1);
  // >= 0.59: 0.7 (3/5, R 3/4) qualifies too, 0.6 still has the larger recall.
  ExpectPoint(PointAtPrecision(c, 0.59), 0.6, 4.0 / 6, 1);
  // Unreachable precision: accept nothing.
  ExpectPoint(PointAtPrecision(PrecisionRecallCurve({0, 1}, {0.9, 0.5}), 0.9),
              std::numeric_limits<double>::infinity(), 1, 0);
  EXPECT_VPR_ERROR(PointAtPrecision(c, 1.5), "precision target", "1.5");
}

TEST(PrCurve, TiedSamplesDoNotDependOnInputOrder) {
  // Swap the two 0.7 samples (positive first vs negative first): same curve.
  std::vector<int> labels = kLabels;
  std::swap(labels[3], labels[4]);
  const std::vector<PrPoint> a = PrecisionRecallCurve(kLabels, kScores), b = PrecisionRecallCurve(labels, kScores);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].precision, b[i].precision);
    EXPECT_EQ(a[i].recall, b[i].recall);
  }
  // Shuffled input order, same samples: same area.
  const std::vector<int> l2 = {0, 1, 0, 1, 0, 1, 1, 0};
  const std::vector<double> s2 = {0.3, 0.6, 0.85, 0.8, 0.7, 0.7, 0.9, 0.4};
  EXPECT_NEAR(AreaUnderPr(PrecisionRecallCurve(l2, s2)), 0.7125, 1e-12);
}

TEST(PrCurve, AllCorrectGivesOne) {
  // Precision 1 at every recall 1/3, 2/3, 1: area 1.
  EXPECT_DOUBLE_EQ(AreaUnderPr(PrecisionRecallCurve({1, 1, 1}, {0.5, 0.9, 0.1})), 1.0);
  EXPECT_DOUBLE_EQ(AreaUnderPr(PrecisionRecallCurve({1}, {0.0})), 1.0);
}

TEST(PrCurve, NoPositivesGivesZero) {
  const std::vector<PrPoint> c = PrecisionRecallCurve({0, 0, 0}, {0.9, 0.5, 0.1});
  for (const PrPoint& p : c) EXPECT_EQ(p.recall, 0.0);
  EXPECT_EQ(AreaUnderPr(c), 0.0);
  EXPECT_EQ(AreaUnderPr(PrecisionRecallCurve({}, {})), 0.0);
}

TEST(PrCurve, BestMatchWrongAtTopScore) {
  // Labels 0,1 with scores 0.9, 0.5: (1,0) -> 0.9: (0, 0) -> 0.5: (1/2, 1). Area = 1*(0+1/2)/2 = 0.25.
  EXPECT_DOUBLE_EQ(AreaUnderPr(PrecisionRecallCurve({0, 1}, {0.9, 0.5})), 0.25);
}

TEST(PrCurve, RejectsBadInput) {
  EXPECT_VPR_ERROR(PrecisionRecallCurve({1, 0}, {0.5}), "2 labels", "1 scores");
  EXPECT_VPR_ERROR(PrecisionRecallCurve({1}, {std::numeric_limits<double>::quiet_NaN()}), "non-finite");
  EXPECT_VPR_ERROR(PrecisionRecallCurve({1}, {std::numeric_limits<double>::infinity()}), "non-finite");
}

}  // namespace
}  // namespace vpr
