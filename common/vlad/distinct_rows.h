// Identical rows of a float matrix, found by their bits: an image's regions often share a bounding box
// (different maps, same positions), hence a regional feature, and its nearest word need be found once.
#pragma once

#include <vector>

namespace vpr {

struct DistinctRows {
  std::vector<int> first;  // first[j]: the lowest row index of the j-th distinct row; ascending
  std::vector<int> of;     // of[i]: which distinct row row i is (first[of[i]] has the same bits as row i)
};

// Groups the n rows of `rows` (n x K, row-major) by equality of all K floats' bits (so -0 and +0
// differ, and a NaN row equals only a NaN row with the same bits). Thread-safe.
DistinctRows FindDistinctRows(const float* rows, int n, int K);

}  // namespace vpr
