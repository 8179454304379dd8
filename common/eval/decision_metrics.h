// How good one decision variable is over a query traverse (issue 12, section 2): its PR curve and
// AUC by the paper's protocol (eval/pr_curve.h: one sample per query, its decision value, positive
// when the reference it chose is correct), Recall@1/5/10 of its ranking, R@100P, max F1 and the
// operating point for a chosen precision.
#pragma once

#include <string>
#include <vector>

#include "eval/ground_truth.h"
#include "eval/pr_curve.h"

namespace vpr {

// One decision variable's output for every query of a traverse.
struct DecisionSamples {
  std::string name;                        // e.g. "cosine", "reranked", "margin", "sequence", "sequence-margin"
  std::vector<std::vector<int>> rankings;  // per query: reference indices, best first (the first is the choice)
  std::vector<double> values;              // per query: the decision value (higher = more confident)
};

struct DecisionMetrics {
  std::string name;
  double auc = 0.0;                       // paper protocol
  double recall_at_1 = 0.0, recall_at_5 = 0.0, recall_at_10 = 0.0;  // over queries with a correct reference
  double recall_at_full_precision = 0.0;  // R@100P, the curve's recall (of the positives)
  double max_f1 = 0.0;
  double precision = 0.0;                 // the precision asked for
  PrPoint operating_point;                // PointAtPrecision(curve, precision): its threshold and recall
  std::vector<PrPoint> curve;
};

// Throws when the sizes disagree, a ranking is empty or a value is not finite.
DecisionMetrics EvaluateDecision(const DecisionSamples& samples, const GroundTruth& ground_truth, double precision);

}  // namespace vpr
