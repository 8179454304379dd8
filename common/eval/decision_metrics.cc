#include "eval/decision_metrics.h"

#include <algorithm>

#include "util/check.h"

namespace vpr {

DecisionMetrics EvaluateDecision(const DecisionSamples& samples, const GroundTruth& ground_truth, double precision) {
  const size_t nq = samples.rankings.size();
  VPR_CHECK(nq > 0, "decision '", samples.name, "': no queries");
  VPR_CHECK(samples.values.size() == nq && static_cast<size_t>(ground_truth.queries()) == nq, "decision '",
            samples.name, "': ", nq, " rankings, ", samples.values.size(), " values, ground truth for ",
            ground_truth.queries(), " queries");
  DecisionMetrics m;
  m.name = samples.name;
  m.precision = precision;
  std::vector<int> labels(nq);
  int with_truth = 0, hits1 = 0, hits5 = 0, hits10 = 0;
  for (size_t q = 0; q < nq; ++q) {
    const std::vector<int>& ranking = samples.rankings[q];
    VPR_CHECK(!ranking.empty(), "decision '", samples.name, "': query ", q, " has no ranked reference");
    const int qi = static_cast<int>(q);
    labels[q] = ground_truth.IsCorrect(qi, ranking[0]) ? 1 : 0;
    if (!ground_truth.HasAnyCorrect(qi)) continue;
    ++with_truth;
    const size_t depth = std::min<size_t>(ranking.size(), 10);
    size_t rank = 0;
    while (rank < depth && !ground_truth.IsCorrect(qi, ranking[rank])) ++rank;
    hits1 += rank < 1;
    hits5 += rank < 5 && rank < depth;
    hits10 += rank < depth;
  }
  m.curve = PrecisionRecallCurve(labels, samples.values);
  m.auc = AreaUnderPr(m.curve);
  const double denom = std::max(1, with_truth);
  m.recall_at_1 = hits1 / denom;
  m.recall_at_5 = hits5 / denom;
  m.recall_at_10 = hits10 / denom;
  m.recall_at_full_precision = RecallAtFullPrecision(m.curve);
  m.max_f1 = MaxF1(m.curve);
  m.operating_point = PointAtPrecision(m.curve, precision);
  return m;
}

}  // namespace vpr
