// Precision-recall curve and its area, exactly as the paper's evaluation computes them: one sample per
// query (its best score; positive when that best match is correct), a threshold at each distinct score
// in descending order (tied scores enter together), precision = TP/(TP+FP), recall = TP/(positives),
// the point (recall 0, precision 1) prepended, trapezoid area over recall.
#pragma once

#include <vector>

namespace vpr {

struct PrPoint {
  double threshold = 0.0;  // samples with score >= threshold are accepted (the prepended point: +inf)
  double precision = 1.0;
  double recall = 0.0;
};

// labels[i] is 1 (the query's best match is correct) or 0. Throws on a size mismatch or non-finite score.
std::vector<PrPoint> PrecisionRecallCurve(const std::vector<int>& labels, const std::vector<double>& scores);

// Trapezoid area under the curve's (recall, precision) points, in the order given. 0 when no sample
// is positive.
double AreaUnderPr(const std::vector<PrPoint>& curve);

// R@100P: the largest recall among the curve's points with precision 1 (the prepended point makes
// it 0 at least).
double RecallAtFullPrecision(const std::vector<PrPoint>& curve);

// The largest F1 = 2 P R / (P + R) over the curve's points (0 where P + R = 0).
double MaxF1(const std::vector<PrPoint>& curve);

// The operating point for a chosen precision: among the points with precision >= `precision`, the
// one with the largest recall (ties: the first, i.e. the higher threshold). The prepended point
// (threshold +inf: accept nothing) is the answer when no other point reaches the precision.
PrPoint PointAtPrecision(const std::vector<PrPoint>& curve, double precision);

}  // namespace vpr
