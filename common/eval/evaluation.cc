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

EvaluationResult EvaluateRankings(std::vector<QueryResult> rankings, const GroundTruth& ground_truth) {
  const int nq = static_cast<int>(rankings.size());
  VPR_CHECK(nq > 0, "evaluation: no queries");
  VPR_CHECK(ground_truth.queries() == nq, "evaluation: ground truth covers ", ground_truth.queries(),
            " queries but there are ", nq);
  EvaluationResult result;
  std::vector<int> labels(nq);
  std::vector<double> best_scores(nq);
  int hits1 = 0, hits5 = 0, hits10 = 0;
  for (int q = 0; q < nq; ++q) {
    QueryResult& qr = rankings[q];
    VPR_CHECK(!qr.top.empty() && qr.top.size() == qr.top_scores.size(), "evaluation: query ", q,
              " has no ranked reference");
    qr.first_correct_rank = -1;
    for (size_t rank = 0; rank < qr.top.size(); ++rank) {
      if (ground_truth.IsCorrect(q, qr.top[rank])) {
        qr.first_correct_rank = static_cast<int>(rank);
        break;
      }
    }
    qr.best_correct = qr.first_correct_rank == 0;
    labels[q] = qr.best_correct ? 1 : 0;
    best_scores[q] = qr.top_scores[0];
    if (ground_truth.HasAnyCorrect(q)) {
      ++result.queries_with_ground_truth;
      const int rank = qr.first_correct_rank;
      hits1 += rank >= 0 && rank < 1;
      hits5 += rank >= 0 && rank < 5;
      hits10 += rank >= 0 && rank < 10;
    }
  }
  result.queries = std::move(rankings);
  result.curve = PrecisionRecallCurve(labels, best_scores);
  result.auc = AreaUnderPr(result.curve);
  const double denom = std::max(1, result.queries_with_ground_truth);
  result.recall_at_1 = hits1 / denom;
  result.recall_at_5 = hits5 / denom;
  result.recall_at_10 = hits10 / denom;
  return result;
}

EvaluationResult EvaluateScores(const std::vector<double>& scores, int nq, int nr, const GroundTruth& ground_truth,
                                int top_k) {
  VPR_CHECK(nq > 0 && nr > 0, "evaluation: needs at least one query and one reference (got ", nq, " and ", nr, ")");
  VPR_CHECK(scores.size() == static_cast<size_t>(nq) * nr, "evaluation: score matrix size mismatch");
  VPR_CHECK(top_k > 0, "evaluation: top_k must be positive");
  std::vector<QueryResult> rankings(nq);
  std::vector<int> order(nr);
  for (int q = 0; q < nq; ++q) {
    const double* s = &scores[static_cast<size_t>(q) * nr];
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return s[a] > s[b]; });
    // Keep the full ranking so first_correct_rank is exact, then cut to top_k.
    QueryResult& qr = rankings[q];
    qr.top = order;
    for (int r : order) qr.top_scores.push_back(s[r]);
  }
  EvaluationResult result = EvaluateRankings(std::move(rankings), ground_truth);
  const size_t keep = std::min<size_t>(top_k, nr);
  for (QueryResult& qr : result.queries) {
    qr.top.resize(keep);
    qr.top_scores.resize(keep);
  }
  return result;
}

}  // namespace vpr
