#include "db/word_block.h"

#include <algorithm>
#include <cassert>

namespace vpr {

namespace {

// Dot product in a fixed order: 32 interleaved partial sums, a fixed pairwise reduction, then the
// K % 32 tail. Eigen's gemv was measured as fast here (memory-bound) but rounds a row differently
// depending on how many rows the block has and where the row sits, which would let identical
// descriptors score differently and break ties by rounding noise.
inline float RowDot(const float* a, const float* b, int K) {
  constexpr int kLanes = 32;
  float acc[kLanes] = {};
  int k = 0;
  for (; k + kLanes <= K; k += kLanes)
    for (int l = 0; l < kLanes; ++l) acc[l] += a[k + l] * b[k + l];
  for (int width = kLanes / 2; width > 0; width /= 2)
    for (int l = 0; l < width; ++l) acc[l] += acc[l + width];
  float sum = acc[0];
  for (; k < K; ++k) sum += a[k] * b[k];
  return sum;
}

}  // namespace

void WordBlock::ReserveOneMore() {
  if (slot_of_row_.size() == slot_of_row_.capacity()) {
    const size_t rows = std::max<size_t>(8, 2 * slot_of_row_.capacity());
    slot_of_row_.reserve(rows);
  }
  const size_t need = values_.size() + static_cast<size_t>(K_);
  if (need > values_.capacity()) values_.reserve(std::max(need, 2 * values_.capacity()));
}

void WordBlock::Append(SlotIndex slot, const float* values) {
  assert(slot_of_row_.empty() || slot_of_row_.back() < slot);
  assert(values_.size() + K_ <= values_.capacity() && slot_of_row_.size() < slot_of_row_.capacity());
  values_.insert(values_.end(), values, values + K_);
  slot_of_row_.push_back(slot);
}

size_t WordBlock::FindRow(SlotIndex slot) const {
  const auto it = std::lower_bound(slot_of_row_.begin(), slot_of_row_.end(), slot);
  if (it == slot_of_row_.end() || *it != slot) return rows();
  return static_cast<size_t>(it - slot_of_row_.begin());
}

void WordBlock::Dot(const float* query, size_t begin, size_t end, float* out) const {
  for (size_t r = begin; r < end; ++r) out[r - begin] = RowDot(row(r), query, K_);
}

void WordBlock::Compact(const std::vector<SlotIndex>& new_slot) {
  const size_t K = static_cast<size_t>(K_);
  size_t kept = 0;
  for (size_t r = 0; r < rows(); ++r) {
    const SlotIndex renamed = new_slot[slot_of_row_[r]];
    if (renamed == kDeadSlot) continue;
    if (kept != r) std::copy_n(values_.begin() + r * K, K, values_.begin() + kept * K);
    slot_of_row_[kept++] = renamed;
  }
  values_.resize(kept * K);
  slot_of_row_.resize(kept);
  if (2 * slot_of_row_.size() < slot_of_row_.capacity()) {
    values_.shrink_to_fit();  // non-binding and non-throwing in libstdc++
    slot_of_row_.shrink_to_fit();
  }
}

}  // namespace vpr
