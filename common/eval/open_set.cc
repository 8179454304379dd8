#include "eval/open_set.h"

#include "util/check.h"

namespace vpr {

OpenSetRange ParseOpenSetRange(const std::string& text, int references) {
  VPR_CHECK(references >= 2, "open set: needs at least 2 references, got ", references);
  if (text.empty() || text == "true") return {references / 2, references};
  const auto colon = text.find(':');
  long first = -1, last = -1;
  size_t used_a = 0, used_b = 0;
  try {
    if (colon != std::string::npos) {
      first = std::stol(text.substr(0, colon), &used_a);
      last = std::stol(text.substr(colon + 1), &used_b);
    }
  } catch (const std::logic_error&) {
    used_a = 0;
  }
  VPR_CHECK(colon != std::string::npos && used_a == colon && used_b == text.size() - colon - 1,
            "--open-set '", text, "': expected A:B, reference indices (the range [A, B) is left out)");
  VPR_CHECK(first >= 0 && first < last && last <= references, "--open-set ", text, ": need 0 <= A < B <= ", references,
            " (the reference count)");
  VPR_CHECK(last - first < references, "--open-set ", text, ": leaves no reference in the map");
  return {static_cast<int>(first), static_cast<int>(last)};
}

std::vector<bool> KeptReferences(const OpenSetRange& range, int references) {
  std::vector<bool> kept(references, true);
  for (int r = range.first; r < range.last && r < references; ++r) kept[r] = false;
  return kept;
}

std::vector<OpenSetCounts> CountOpenSet(const std::vector<DecisionSamples>& open,
                                        const std::vector<DecisionMetrics>& closed, const GroundTruth& ground_truth,
                                        const std::vector<bool>& kept) {
  std::vector<OpenSetCounts> out;
  for (const DecisionSamples& samples : open) {
    const DecisionMetrics* metrics = nullptr;
    for (const DecisionMetrics& m : closed)
      if (m.name == samples.name) metrics = &m;
    VPR_CHECK(metrics != nullptr, "open set: no closed-set threshold for decision '", samples.name, "'");
    VPR_CHECK(static_cast<int>(samples.values.size()) == ground_truth.queries(), "open set: decision '", samples.name,
              "' has ", samples.values.size(), " queries, the ground truth ", ground_truth.queries());
    OpenSetCounts c;
    c.name = samples.name;
    c.threshold = metrics->operating_point.threshold;
    for (int q = 0; q < ground_truth.queries(); ++q) {
      bool known = false;
      for (int r : ground_truth.Correct(q)) known = known || (r < static_cast<int>(kept.size()) && kept[r]);
      const bool accepted = samples.values[q] >= c.threshold;
      if (!known) {
        ++c.unknown_queries;
        c.declared_known += accepted;
      } else {
        ++c.known_queries;
        c.known_accepted += accepted;
        c.known_accepted_correct += accepted && ground_truth.IsCorrect(q, samples.rankings[q].front());
      }
    }
    out.push_back(c);
  }
  return out;
}

}  // namespace vpr
