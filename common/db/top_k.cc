#include "db/top_k.h"

#include <algorithm>
#include <cmath>

namespace vpr {

bool RanksBefore(const Match& a, const Match& b) {
  const bool a_nan = std::isnan(a.score), b_nan = std::isnan(b.score);
  if (a_nan != b_nan) return b_nan;
  if (!a_nan && a.score != b.score) return a.score > b.score;
  return a.id < b.id;
}

std::vector<Match> SelectTopK(std::vector<Match> candidates, int k) {
  const size_t keep = std::min(candidates.size(), static_cast<size_t>(std::max(k, 0)));
  if (keep < candidates.size()) {
    std::nth_element(candidates.begin(), candidates.begin() + keep, candidates.end(), RanksBefore);
    candidates.resize(keep);
  }
  std::sort(candidates.begin(), candidates.end(), RanksBefore);
  return candidates;
}

}  // namespace vpr
