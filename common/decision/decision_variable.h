// The decision variables a known-place decision can be taken on (issue 12, section 2): each is one
// number per query, higher = more confident, compared with a threshold the user calibrated with
// `vpr eval --precision P` (docs/results.md).
#pragma once

#include <string>

namespace vpr {

enum class DecisionVariable {
  kCosine,          // the best VLAD cosine
  kReranked,        // the best final score of the decision list (cosine + w * inliers / regions)
  kMargin,          // that score minus the best outside the best one's neighbourhood (decision/margin.h)
  kSequence,        // the best sequence's mean cosine (decision/sequence_matcher.h)
  kSequenceMargin,  // that minus the best sequence ending outside its neighbourhood
};

// "cosine", "reranked", "margin", "sequence", "sequence-margin" (the names of `vpr eval`'s table).
const char* ToString(DecisionVariable variable);
// The inverse; throws vpr::Error naming the text and the choices.
DecisionVariable ParseDecisionVariable(const std::string& text);
// Whether the variable needs sequence matching.
bool IsSequenceVariable(DecisionVariable variable);

}  // namespace vpr
