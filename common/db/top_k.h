// Top-k selection of scored references: best score first, ties to the lower id.
#pragma once

#include <vector>

#include "db/reference_database.h"

namespace vpr {

// The order of results: higher score first, then lower id. A NaN score ranks below every number
// (it can only come from overflowing values; the comparison must stay a strict weak order).
bool RanksBefore(const Match& a, const Match& b);

// The min(k, candidates.size()) best candidates in RanksBefore order, by partial selection
// (nth_element, then sorting only the k kept): O(n + k log k).
std::vector<Match> SelectTopK(std::vector<Match> candidates, int k);

}  // namespace vpr
