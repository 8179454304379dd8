// The decision layer run offline over a query traverse against a reference traverse (`vpr eval`):
// query by query in traverse order, the same calls a matcher makes for each query
// (decision/single_image.h, decision/sequence_matcher.h). The references form one source,
// "references", their frame being their index; the queries form one stream, frame = index.
#pragma once

#include <vector>

#include "decision/sequence_matcher.h"
#include "decision/single_image.h"
#include "eval/decision_metrics.h"
#include "rerank/region_signature.h"

namespace vpr {

struct TraverseDecisionOptions {
  SingleImageOptions single;          // the decision list, re-ranking and margin
  bool sequence = false;              // also run sequence matching over the query stream
  SequenceOptions sequence_options;   // its settings
  void Check() const;
};

struct QueryDecision {
  std::vector<int> cosine_ranking;  // every kept reference, by cosine (ties: lower index)
  float best_cosine = 0.f;          // the first one's cosine
  SingleImageDecision single;       // candidate ids are reference indices
  SequenceResult sequence;          // with options.sequence; frames are reference indices
};

// `scores`: VLAD cosine, queries x references, row-major. Signatures: empty vectors (no re-ranking
// possible), or one per query and one per reference. `kept`: empty (all references), or one flag
// per reference (false: the reference is left out, as if the map did not hold it: open set).
std::vector<QueryDecision> DecideTraverse(const std::vector<float>& scores, int num_queries, int num_references,
                                          const std::vector<RegionSignature>& query_signatures,
                                          const std::vector<RegionSignature>& reference_signatures,
                                          const std::vector<bool>& kept, const TraverseDecisionOptions& options);

// The decision variables of `decisions`, in this order: "cosine" (the best cosine), "reranked" (the
// best final score; with re-ranking on), "margin" (of the final scores over the decision list),
// "sequence" and "sequence-margin" (with sequence matching on). Rankings: cosine's; the decision
// list followed by the other references in cosine order; the sequence's best end frames.
std::vector<DecisionSamples> DecisionSamplesOf(const std::vector<QueryDecision>& decisions,
                                               const TraverseDecisionOptions& options);

}  // namespace vpr
