// Open-set evaluation (issue 12, section 2): queries whose place is not in the map must not be
// declared known. The references of a range of places are left out; the queries left with no
// correct reference are the unknown ones, and each decision variable, at the threshold calibrated
// on the closed set, is counted on how many of them it wrongly declares known.
#pragma once

#include <string>
#include <vector>

#include "eval/decision_metrics.h"
#include "eval/ground_truth.h"

namespace vpr {

// The references left out: indices [first, last).
struct OpenSetRange {
  int first = 0;
  int last = 0;
};

// "A:B" (0 <= A < B <= references), or "" / "true" for the second half [references / 2, references).
// Throws naming the text for anything else.
OpenSetRange ParseOpenSetRange(const std::string& text, int references);

// Flags for DecideTraverse: false inside the range.
std::vector<bool> KeptReferences(const OpenSetRange& range, int references);

struct OpenSetCounts {
  std::string name;              // the decision variable
  double threshold = 0.0;        // calibrated on the closed set (DecisionMetrics::operating_point)
  int unknown_queries = 0;       // queries with no correct reference among the kept ones
  int declared_known = 0;        // of them, decision value >= threshold: false loop closures
  int known_queries = 0;         // the others
  int known_accepted = 0;        // of them, value >= threshold
  int known_accepted_correct = 0;  // ... and the chosen reference correct
};

// `open`: the decision variables computed with the range left out; `closed`: the same variables'
// closed-set metrics (matched by name), whose operating points give the thresholds.
std::vector<OpenSetCounts> CountOpenSet(const std::vector<DecisionSamples>& open,
                                        const std::vector<DecisionMetrics>& closed, const GroundTruth& ground_truth,
                                        const std::vector<bool>& kept);

}  // namespace vpr
