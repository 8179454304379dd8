#include "eval/traverse_decisions.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

#include "util/check.h"

namespace vpr {

namespace {
const char* const kReferenceSource = "references";
}  // namespace

void TraverseDecisionOptions::Check() const {
  single.Check();
  if (sequence) sequence_options.Check();
}

std::vector<QueryDecision> DecideTraverse(const std::vector<float>& scores, int nq, int nr,
                                          const std::vector<RegionSignature>& query_signatures,
                                          const std::vector<RegionSignature>& reference_signatures,
                                          const std::vector<bool>& kept, const TraverseDecisionOptions& options) {
  options.Check();
  VPR_CHECK(nq > 0 && nr > 0, "decisions: needs at least one query and one reference (got ", nq, " and ", nr, ")");
  VPR_CHECK(scores.size() == static_cast<size_t>(nq) * nr, "decisions: ", scores.size(), " scores for ", nq, " x ", nr);
  VPR_CHECK(query_signatures.empty() || query_signatures.size() == static_cast<size_t>(nq),
            "decisions: ", query_signatures.size(), " query signatures for ", nq, " queries");
  VPR_CHECK(reference_signatures.empty() || reference_signatures.size() == static_cast<size_t>(nr),
            "decisions: ", reference_signatures.size(), " reference signatures for ", nr, " references");
  VPR_CHECK(kept.empty() || kept.size() == static_cast<size_t>(nr), "decisions: ", kept.size(), " flags for ", nr,
            " references");
  auto is_kept = [&](int r) { return kept.empty() || kept[r]; };
  std::vector<int> references;
  for (int r = 0; r < nr; ++r)
    if (is_kept(r)) references.push_back(r);
  VPR_CHECK(!references.empty(), "decisions: every reference is left out");

  const RegionSignature none;
  SequenceMatcher sequence(options.sequence ? options.sequence_options : SequenceOptions{});
  std::vector<QueryDecision> out(nq);
  for (int q = 0; q < nq; ++q) {
    const float* s = &scores[static_cast<size_t>(q) * nr];
    QueryDecision& d = out[q];
    d.cosine_ranking = references;
    std::stable_sort(d.cosine_ranking.begin(), d.cosine_ranking.end(), [&](int a, int b) { return s[a] > s[b]; });
    d.best_cosine = s[d.cosine_ranking.front()];
    std::vector<Candidate> candidates;
    const size_t k = std::min(d.cosine_ranking.size(), static_cast<size_t>(options.single.candidates));
    for (size_t i = 0; i < k; ++i) {
      const int r = d.cosine_ranking[i];
      candidates.push_back({static_cast<uint64_t>(r), kReferenceSource, r, s[r], s[r], -1});
    }
    const RegionSignature& query_signature = query_signatures.empty() ? none : query_signatures[q];
    d.single = DecideSingleImage(
        query_signature, std::move(candidates),
        [&](const Candidate& c) { return reference_signatures.empty() ? nullptr : &reference_signatures[c.id]; },
        options.single);
    if (options.sequence) {
      SourceScores row{kReferenceSource, 0, std::vector<float>(s, s + nr)};
      for (int r = 0; r < nr; ++r)
        if (!is_kept(r)) row.scores[r] = NAN;
      std::vector<SourceScores> per_source;
      per_source.push_back(std::move(row));
      d.sequence = sequence.Push(q, 0, std::move(per_source));
      VPR_CHECK(d.sequence.valid, "decisions: no sequence could be scored for query ", q);
    }
  }
  return out;
}

std::vector<DecisionSamples> DecisionSamplesOf(const std::vector<QueryDecision>& decisions,
                                               const TraverseDecisionOptions& options) {
  DecisionSamples cosine{"cosine", {}, {}}, reranked{"reranked", {}, {}}, margin{"margin", {}, {}};
  DecisionSamples sequence{"sequence", {}, {}}, sequence_margin{"sequence-margin", {}, {}};
  for (const QueryDecision& d : decisions) {
    cosine.rankings.push_back(d.cosine_ranking);
    cosine.values.push_back(d.best_cosine);
    // The decision list, then the rest in cosine order.
    std::vector<int> final_ranking;
    std::set<int> listed;
    for (const Candidate& c : d.single.candidates) {
      final_ranking.push_back(static_cast<int>(c.id));
      listed.insert(static_cast<int>(c.id));
    }
    for (int r : d.cosine_ranking)
      if (!listed.count(r)) final_ranking.push_back(r);
    reranked.rankings.push_back(final_ranking);
    reranked.values.push_back(d.single.candidates.front().score);
    margin.rankings.push_back(std::move(final_ranking));
    margin.values.push_back(d.single.margin);
    if (options.sequence) {
      std::vector<int> seq_ranking;
      for (const SequenceMatch& m : d.sequence.top) seq_ranking.push_back(static_cast<int>(m.frame));
      sequence.rankings.push_back(seq_ranking);
      sequence.values.push_back(d.sequence.best.score);
      sequence_margin.rankings.push_back(std::move(seq_ranking));
      sequence_margin.values.push_back(d.sequence.margin);
    }
  }
  std::vector<DecisionSamples> out;
  out.push_back(std::move(cosine));
  if (options.single.rerank) out.push_back(std::move(reranked));
  out.push_back(std::move(margin));
  if (options.sequence) {
    out.push_back(std::move(sequence));
    out.push_back(std::move(sequence_margin));
  }
  return out;
}

}  // namespace vpr
