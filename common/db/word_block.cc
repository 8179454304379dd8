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

// The same order over a half row: each 32-value chunk is widened exactly, then accumulated as above,
// so a half row scores bit-identically to a float row holding the same (rounded) values.
inline float RowDotHalf(const Half* a, const float* b, int K) {
  constexpr int kLanes = 32;
  float acc[kLanes] = {};
  float wide[kLanes];
  int k = 0;
  for (; k + kLanes <= K; k += kLanes) {
    Widen32(a + k, wide);
    for (int l = 0; l < kLanes; ++l) acc[l] += wide[l] * b[k + l];
  }
  for (int width = kLanes / 2; width > 0; width /= 2)
    for (int l = 0; l < width; ++l) acc[l] += acc[l + width];
  float sum = acc[0];
  for (; k < K; ++k) sum += HalfToFloatScalar(a[k]) * b[k];
  return sum;
}

}  // namespace

void WordBlock::ReserveOneMore() {
  if (slot_of_row_.size() == slot_of_row_.capacity()) {
    const size_t rows = std::max<size_t>(8, 2 * slot_of_row_.capacity());
    slot_of_row_.reserve(rows);
  }
  if (half_) {
    const size_t need = halves_.size() + static_cast<size_t>(K_);
    if (need > halves_.capacity()) halves_.reserve(std::max(need, 2 * halves_.capacity()));
  } else {
    const size_t need = values_.size() + static_cast<size_t>(K_);
    if (need > values_.capacity()) values_.reserve(std::max(need, 2 * values_.capacity()));
  }
}

void WordBlock::Append(SlotIndex slot, const float* values) {
  assert(slot_of_row_.empty() || slot_of_row_.back() < slot);
  assert(slot_of_row_.size() < slot_of_row_.capacity());
  if (half_) {
    assert(halves_.size() + K_ <= halves_.capacity());
    const size_t at = halves_.size();
    halves_.resize(at + static_cast<size_t>(K_));  // within capacity: no allocation
    FloatsToHalves(values, static_cast<size_t>(K_), halves_.data() + at);
  } else {
    assert(values_.size() + K_ <= values_.capacity());
    values_.insert(values_.end(), values, values + K_);
  }
  slot_of_row_.push_back(slot);
}

size_t WordBlock::FindRow(SlotIndex slot) const {
  const auto it = std::lower_bound(slot_of_row_.begin(), slot_of_row_.end(), slot);
  if (it == slot_of_row_.end() || *it != slot) return rows();
  return static_cast<size_t>(it - slot_of_row_.begin());
}

void WordBlock::CopyRow(size_t r, float* out) const {
  const size_t K = static_cast<size_t>(K_);
  if (half_)
    HalvesToFloats(halves_.data() + r * K, K, out);
  else
    std::copy_n(values_.data() + r * K, K, out);
}

void WordBlock::Dot(const float* query, size_t begin, size_t end, float* out) const {
  const size_t K = static_cast<size_t>(K_);
  if (half_) {
    for (size_t r = begin; r < end; ++r) out[r - begin] = RowDotHalf(halves_.data() + r * K, query, K_);
  } else {
    for (size_t r = begin; r < end; ++r) out[r - begin] = RowDot(values_.data() + r * K, query, K_);
  }
}

void WordBlock::Compact(const std::vector<SlotIndex>& new_slot) {
  const size_t K = static_cast<size_t>(K_);
  size_t kept = 0;
  for (size_t r = 0; r < rows(); ++r) {
    const SlotIndex renamed = new_slot[slot_of_row_[r]];
    if (renamed == kDeadSlot) continue;
    if (kept != r) {
      if (half_)
        std::copy_n(halves_.begin() + r * K, K, halves_.begin() + kept * K);
      else
        std::copy_n(values_.begin() + r * K, K, values_.begin() + kept * K);
    }
    slot_of_row_[kept++] = renamed;
  }
  if (half_)
    halves_.resize(kept * K);
  else
    values_.resize(kept * K);
  slot_of_row_.resize(kept);
  if (2 * slot_of_row_.size() < slot_of_row_.capacity()) {
    values_.shrink_to_fit();  // non-binding and non-throwing in libstdc++
    halves_.shrink_to_fit();
    slot_of_row_.shrink_to_fit();
  }
}

}  // namespace vpr
