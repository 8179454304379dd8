// The single-image decision for one query (issue 12, sections 1 and 2): the decision list is the K
// best references by VLAD cosine (ties: lower id); each is re-scored by spatial verification of its
// region signature against the query's, final = cosine + weight * inliers / (query regions); the list
// is ordered by final score (FinalBefore) and the margin is taken over it.
//
// The same function runs offline (`vpr eval`) and in a matcher. Sharding keeps the numbers: each
// reference's final score depends only on the query and that reference, so the K best by cosine of
// the union of the shards' decision lists are exactly the unsharded list (MergeSingleImage).
#pragma once

#include <functional>
#include <vector>

#include "decision/candidate.h"
#include "decision/margin.h"
#include "rerank/region_signature.h"

namespace vpr {

struct SingleImageOptions {
  int candidates = 10;     // K: the decision list is the K best references by cosine (>= 1)
  bool rerank = true;      // re-score the list by spatial verification (where signatures exist)
  float tolerance = 2.0f;  // cells: an inlier's displacement is within this of the consensus on both axes
  float weight = 1.0f;     // final = cosine + weight * inliers / (regions of the query's signature)
  MarginOptions margin;    // neighbourhood of the margin's runner-up
  void Check() const;
};

struct SingleImageDecision {
  std::vector<Candidate> candidates;  // the decision list, best first (FinalBefore)
  float margin = 0.f;                 // Margin over the list
  bool reranked = false;              // re-ranking ran (options.rerank and the query has a signature)
};

// The re-ranked score of one candidate (the formula above); the query must have regions.
float RerankedScore(float cosine, int inliers, int query_regions, const SingleImageOptions& options);

// `candidates`: the references searched, at least their K best by cosine (more are cut off; fewer
// when fewer exist), in any order, with id, source, frame and cosine set. `signature_of` returns a
// candidate's signature or nullptr; a candidate without one keeps score = cosine and inliers = -1
// (re-ranking unavailable for it). With re-ranking off or an empty query signature every score is
// the cosine.
SingleImageDecision DecideSingleImage(const RegionSignature& query, std::vector<Candidate> candidates,
                                      const std::function<const RegionSignature*(const Candidate&)>& signature_of,
                                      const SingleImageOptions& options);

// A client's merge of shard answers: each shard's decision (its whole list of K, scores as the shard
// computed them; its margin is not used). The K best by cosine of the union, ordered by final score,
// with the margin over them: equal to DecideSingleImage over all references at once. `reranked` is
// true when any shard re-ranked.
SingleImageDecision MergeSingleImage(const std::vector<SingleImageDecision>& shards, const SingleImageOptions& options);

}  // namespace vpr
