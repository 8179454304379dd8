// The decision layer run offline over a query traverse against a reference traverse (`vpr eval`):
// the references are enrolled into an in-memory reference database and every query, in traverse
// order, is decided by the QueryDecider a matcher answers with (decision/query_decider.h), so the
// offline numbers are the services' by construction. The references form one source,
// "references", their frame being their index; the queries form one stream, "queries", frame = index.
#pragma once

#include <vector>

#include "decision/query_decider.h"
#include "eval/decision_metrics.h"
#include "rerank/region_signature.h"
#include "vlad/vlad_descriptor.h"

namespace vpr {

struct TraverseDecisionOptions {
  SingleImageOptions single;          // the decision list, re-ranking and margin
  bool sequence = false;              // also run sequence matching over the query stream
  SequenceOptions sequence_options;   // its settings
  void Check() const;
  // The decider's options for these settings (the known-place decision is not used offline).
  DeciderOptions ForDecider() const;
};

struct QueryDecision {
  std::vector<int> cosine_ranking;  // the best references by cosine (ties: lower index): max(10, K) of them
  float best_cosine = 0.f;          // the first one's cosine
  SingleImageDecision single;       // the decision list; candidate ids are reference indices
  SequenceResult sequence;          // with options.sequence; frames are reference indices
};

// The names of the offline streams.
constexpr const char* kTraverseReferenceSource = "references";
constexpr const char* kTraverseQuerySource = "queries";

// Descriptors of one vocabulary (same V, K). Signatures: empty vectors (no re-ranking possible), or
// one per query and one per reference. `kept`: empty (all references), or one flag per reference
// (false: the reference is left out, as if the map did not hold it: open set). Throws vpr::Error
// for mismatched sizes, every reference left out, or a query no sequence could be scored for.
std::vector<QueryDecision> DecideTraverse(const std::vector<VladDescriptor>& queries,
                                          const std::vector<RegionSignature>& query_signatures,
                                          const std::vector<VladDescriptor>& references,
                                          const std::vector<RegionSignature>& reference_signatures,
                                          const std::vector<bool>& kept, const TraverseDecisionOptions& options);

// The decision variables of `decisions`, in this order: "cosine" (the best cosine), "reranked" (the
// best final score; with re-ranking on), "margin" (of the final scores over the decision list),
// "sequence" and "sequence-margin" (with sequence matching on). Rankings: cosine's; the decision
// list followed by the other references in cosine order; the sequence's best end frames.
std::vector<DecisionSamples> DecisionSamplesOf(const std::vector<QueryDecision>& decisions,
                                               const TraverseDecisionOptions& options);

}  // namespace vpr
