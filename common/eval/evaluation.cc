#include "eval/evaluation.h"

#include <algorithm>
#include <numeric>

#include "util/check.h"

namespace vpr {

EvaluationResult Evaluate(const std::vector<VladDescriptor>& queries, const std::vector<VladDescriptor>& references,
                          const GroundTruth& ground_truth, int top_k) {
  const int nq = static_cast<int>(queries.size()), nr = static_cast<int>(references.size());
  std::vector<double> scores(static_cast<size_t>(nq) * nr);
  for (int q = 0; q < nq; ++q)
    for (int r = 0; r < nr; ++r) scores[static_cast<size_t>(q) * nr + r] = Score(queries[q], references[r]);
  return EvaluateScores(scores, nq, nr, ground_truth, top_k);
}

EvaluationResult EvaluateScores(const std::vector<double>& scores, int nq, int nr, const GroundTruth& ground_truth,
                                int top_k) {
  VPR_CHECK(nq > 0 && nr > 0, "evaluation: needs at least one query and one reference (got ", nq, " and ", nr, ")");
  VPR_CHECK(scores.size() == static_cast<size_t>(nq) * nr, "evaluation: score matrix size mismatch");
  VPR_CHECK(ground_truth.queries() == nq, "evaluation: ground truth covers ", ground_truth.queries(),
            " queries but there are ", nq);
  VPR_CHECK(top_k > 0, "evaluation: top_k must be positive");
  EvaluationResult result;
  result.queries.resize(nq);
  std::vector<int> labels(nq);
  std::vector<double> best_scores(nq);
  int hits1 = 0, hits5 = 0, hits10 = 0;
  std::vector<int> order(nr);
  for (int q = 0; q < nq; ++q) {
    const double* s = &scores[static_cast<size_t>(q) * nr];
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return s[a] > s[b]; });
    QueryResult& qr = result.queries[q];
    const int keep = std::min(top_k, nr);
    qr.top.assign(order.begin(), order.begin() + keep);
    for (int r : qr.top) qr.top_scores.push_back(s[r]);
    for (int rank = 0; rank < nr; ++rank) {
      if (ground_truth.IsCorrect(q, order[rank])) {
        qr.first_correct_rank = rank;
        break;
      }
    }
    qr.best_correct = qr.first_correct_rank == 0;
    labels[q] = qr.best_correct ? 1 : 0;
    best_scores[q] = s[order[0]];
    if (ground_truth.HasAnyCorrect(q)) {
      ++result.queries_with_ground_truth;
      const int rank = qr.first_correct_rank;
      hits1 += rank >= 0 && rank < 1;
      hits5 += rank >= 0 && rank < 5;
      hits10 += rank >= 0 && rank < 10;
    }
  }
  result.curve = PrecisionRecallCurve(labels, best_scores);
  result.auc = AreaUnderPr(result.curve);
  const double denom = std::max(1, result.queries_with_ground_truth);
  result.recall_at_1 = hits1 / denom;
  result.recall_at_5 = hits5 / denom;
  result.recall_at_10 = hits10 / denom;
  return result;
}

}  // namespace vpr
