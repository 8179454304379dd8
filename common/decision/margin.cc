#include "decision/margin.h"

#include <cstdlib>

#include "util/check.h"

namespace vpr {

void MarginOptions::Check() const { VPR_CHECK(window >= 0, "margin: window must be >= 0 frames, got ", window); }

bool InNeighbourhood(const std::string& best_source, int64_t best_frame, const std::string& source, int64_t frame,
                     int window) {
  return source == best_source && std::llabs(frame - best_frame) <= window;
}

float Margin(const std::vector<Candidate>& candidates, const MarginOptions& options) {
  options.Check();
  if (candidates.empty()) return 0.f;
  size_t best = 0;
  for (size_t i = 1; i < candidates.size(); ++i)
    if (FinalBefore(candidates[i], candidates[best])) best = i;
  const Candidate& b = candidates[best];
  bool found = false;
  float runner_up = 0.f;
  for (const Candidate& c : candidates) {
    if (InNeighbourhood(b.source, b.frame, c.source, c.frame, options.window)) continue;
    if (!found || c.score > runner_up) runner_up = c.score;
    found = true;
  }
  return b.score - (found ? runner_up : 0.f);
}

}  // namespace vpr
