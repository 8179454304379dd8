// Query traverse against reference traverse: best match, top-k, AUC-PR and Recall@k.
#pragma once

#include <vector>

#include "eval/ground_truth.h"
#include "eval/pr_curve.h"
#include "vlad/vlad_descriptor.h"

namespace vpr {

struct QueryResult {
  std::vector<int> top;             // reference indices, best first (ties: lower index first)
  std::vector<double> top_scores;   // their scores
  bool best_correct = false;        // top[0] is a correct reference
  int first_correct_rank = -1;      // 0-based rank of the first correct reference in the full ranking, -1 none
};

struct EvaluationResult {
  std::vector<QueryResult> queries;
  std::vector<PrPoint> curve;
  double auc = 0.0;
  double recall_at_1 = 0.0, recall_at_5 = 0.0, recall_at_10 = 0.0;  // over queries with a correct reference
  int queries_with_ground_truth = 0;
};

// Ranks every reference for every query by Score(); keeps `top_k` per query.
EvaluationResult Evaluate(const std::vector<VladDescriptor>& queries, const std::vector<VladDescriptor>& references,
                          const GroundTruth& ground_truth, int top_k = 10);

// The metrics from rankings made elsewhere (e.g. a matcher's answers): each query's `top` and
// `top_scores`, best first, as far as they go. A correct reference beyond the given list counts as
// not found. Fills best_correct / first_correct_rank (within the list), the curve, AUC and Recall@k.
EvaluationResult EvaluateRankings(std::vector<QueryResult> rankings, const GroundTruth& ground_truth);

// The same from a precomputed score matrix (queries x references, row-major): lets tests and other
// scorers share the ranking and metrics.
EvaluationResult EvaluateScores(const std::vector<double>& scores, int num_queries, int num_references,
                                const GroundTruth& ground_truth, int top_k = 10);

}  // namespace vpr
