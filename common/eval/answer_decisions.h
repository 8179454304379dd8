// The decision variables of a running matcher's answers (`vpr eval --answers`, the answers CSV of
// vpr-extractor), built as DecisionSamplesOf builds them offline (eval/traverse_decisions.h), so
// that both score to the same table: query i is the answer of query frame i, reference index the
// matched reference's frame.
#pragma once

#include <string>
#include <vector>

#include "eval/decision_metrics.h"
#include "io/answers_csv.h"

namespace vpr {

// `answers`: one per query, in frame order 0..n-1, each answered with matches. The samples, in
// DecisionSamplesOf's order:
// - "cosine": the matches by cosine (ties: lower frame), the highest cosine;
// - "reranked" (when some answer is re-ranked): the matches as answered, the first one's score;
// - "margin": the same ranking, the answer's margin;
// - "sequence", "sequence-margin" (when some answer has a sequence): the sequence's reference frame
//   (only the best one: R@5 and R@10 of these count it alone), its score and its margin.
// Throws vpr::Error naming `path` and the query frame when one answer has a sequence and another
// has none (a matcher restarted, or out-of-order frames), as the offline evaluation has one for all.
std::vector<DecisionSamples> AnswerDecisionSamples(const std::vector<AnswerRecord>& answers, const std::string& path);

}  // namespace vpr
