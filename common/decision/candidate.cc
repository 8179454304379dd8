#include "decision/candidate.h"

#include <algorithm>

namespace vpr {

bool CosineBefore(const Candidate& a, const Candidate& b) {
  if (a.cosine != b.cosine) return a.cosine > b.cosine;
  return a.id < b.id;
}

bool FinalBefore(const Candidate& a, const Candidate& b) {
  if (a.score != b.score) return a.score > b.score;
  return CosineBefore(a, b);
}

std::vector<Candidate> SelectByCosine(std::vector<Candidate> candidates, int k) {
  const size_t keep = std::min(candidates.size(), static_cast<size_t>(std::max(k, 0)));
  std::partial_sort(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(keep), candidates.end(),
                    CosineBefore);
  candidates.resize(keep);
  return candidates;
}

}  // namespace vpr
