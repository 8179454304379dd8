#include "eval/pr_curve.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "util/check.h"

namespace vpr {

std::vector<PrPoint> PrecisionRecallCurve(const std::vector<int>& labels, const std::vector<double>& scores) {
  VPR_CHECK(labels.size() == scores.size(), "PR curve: ", labels.size(), " labels but ", scores.size(), " scores");
  for (double s : scores) VPR_CHECK(std::isfinite(s), "PR curve: non-finite score");
  const size_t n = scores.size();
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return scores[a] > scores[b]; });
  const long positives = std::count_if(labels.begin(), labels.end(), [](int l) { return l != 0; });

  std::vector<PrPoint> curve;
  curve.push_back({std::numeric_limits<double>::infinity(), 1.0, 0.0});
  long tp = 0, fp = 0;
  for (size_t i = 0; i < n;) {
    const double t = scores[order[i]];
    for (; i < n && scores[order[i]] == t; ++i) (labels[order[i]] ? tp : fp)++;
    const double precision = static_cast<double>(tp) / static_cast<double>(tp + fp);
    const double recall = positives > 0 ? static_cast<double>(tp) / static_cast<double>(positives) : 0.0;
    curve.push_back({t, precision, recall});
  }
  return curve;
}

double AreaUnderPr(const std::vector<PrPoint>& curve) {
  double area = 0.0;
  for (size_t i = 1; i < curve.size(); ++i)
    area += (curve[i].recall - curve[i - 1].recall) * (curve[i].precision + curve[i - 1].precision) / 2.0;
  return area;
}

double RecallAtFullPrecision(const std::vector<PrPoint>& curve) { return PointAtPrecision(curve, 1.0).recall; }

double MaxF1(const std::vector<PrPoint>& curve) {
  double best = 0.0;
  for (const PrPoint& p : curve)
    if (p.precision + p.recall > 0.0) best = std::max(best, 2.0 * p.precision * p.recall / (p.precision + p.recall));
  return best;
}

PrPoint PointAtPrecision(const std::vector<PrPoint>& curve, double precision) {
  VPR_CHECK(std::isfinite(precision) && precision >= 0.0 && precision <= 1.0, "precision target must be in [0, 1], got ",
            precision);
  PrPoint best;  // the prepended point: threshold +inf, precision 1, recall 0
  best.threshold = std::numeric_limits<double>::infinity();
  for (const PrPoint& p : curve)
    if (p.precision >= precision && p.recall > best.recall) best = p;
  return best;
}

}  // namespace vpr
