#include "eval/traverse_decisions.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "util/check.h"

namespace vpr {

void TraverseDecisionOptions::Check() const {
  single.Check();
  if (sequence) sequence_options.Check();
}

DeciderOptions TraverseDecisionOptions::ForDecider() const {
  DeciderOptions d;
  d.single = single;
  d.sequence = sequence;
  d.sequence_options = sequence_options;
  d.max_streams = 1;
  return d;
}

std::vector<QueryDecision> DecideTraverse(const std::vector<VladDescriptor>& queries,
                                          const std::vector<RegionSignature>& query_signatures,
                                          const std::vector<VladDescriptor>& references,
                                          const std::vector<RegionSignature>& reference_signatures,
                                          const std::vector<bool>& kept, const TraverseDecisionOptions& options) {
  options.Check();
  const size_t nq = queries.size(), nr = references.size();
  VPR_CHECK(nq > 0 && nr > 0, "decisions: needs at least one query and one reference (got ", nq, " and ", nr, ")");
  VPR_CHECK(query_signatures.empty() || query_signatures.size() == nq, "decisions: ", query_signatures.size(),
            " query signatures for ", nq, " queries");
  VPR_CHECK(reference_signatures.empty() || reference_signatures.size() == nr, "decisions: ",
            reference_signatures.size(), " reference signatures for ", nr, " references");
  VPR_CHECK(kept.empty() || kept.size() == nr, "decisions: ", kept.size(), " flags for ", nr, " references");
  VPR_CHECK(kept.empty() || std::count(kept.begin(), kept.end(), true) > 0, "decisions: every reference is left out");

  // The map: each kept reference at frame = its index (ids are the database's own).
  DatabaseOptions db;
  db.vocabulary_id = "offline traverse";
  db.V = references.front().V;
  db.K = references.front().K;
  db.threads = 1;
  const std::unique_ptr<ReferenceDatabase> database = CreateDatabase(db);
  for (size_t r = 0; r < nr; ++r) {
    if (!kept.empty() && !kept[r]) continue;
    ReferenceInfo info;
    info.source = kTraverseReferenceSource;
    info.frame = static_cast<int64_t>(r);
    if (!reference_signatures.empty()) info.regions = reference_signatures[r];
    database->Add(info, references[r]);
  }

  QueryDecider decider(*database, options.ForDecider());
  auto index_of = [](const Candidate& c) { return static_cast<int>(c.frame); };
  std::vector<QueryDecision> out(nq);
  for (size_t q = 0; q < nq; ++q) {
    DeciderQuery query;
    query.descriptor = queries[q];
    if (!query_signatures.empty()) query.regions = query_signatures[q];
    query.source = kTraverseQuerySource;
    query.frame = static_cast<int64_t>(q);
    query.params.k = std::max(10, options.single.candidates);  // Recall@10 of every ranking
    const DeciderAnswer a = decider.Decide(std::move(query));
    QueryDecision& d = out[q];
    std::vector<Candidate> by_cosine = a.matches;
    std::sort(by_cosine.begin(), by_cosine.end(), CosineBefore);
    for (const Candidate& c : by_cosine) d.cosine_ranking.push_back(index_of(c));
    d.best_cosine = a.best_cosine;
    d.single.candidates.assign(a.matches.begin(), a.matches.begin() + static_cast<std::ptrdiff_t>(a.list_size));
    for (Candidate& c : d.single.candidates) c.id = static_cast<uint64_t>(index_of(c));
    d.single.margin = a.margin;
    d.single.reranked = a.reranked;
    if (options.sequence) {
      d.sequence = a.sequence;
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
