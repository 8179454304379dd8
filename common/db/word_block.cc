#include "db/word_block.h"

#include <algorithm>
#include <cassert>

#include "vlad/fixed_order_dot.h"

namespace vpr {

namespace {

// Float rows are scored with FixedOrderDot (vlad/fixed_order_dot.h): 32 interleaved partial sums, a
// fixed pairwise reduction, then the K % 32 tail. Eigen's gemv was measured as fast here (memory-bound)
// but rounds a row differently depending on how many rows the block has and where the row sits, which
// would let identical descriptors score differently and break ties by rounding noise.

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
  if (half_)
    halves_.ReserveOneMore();
  else
    floats_.ReserveOneMore();
}

void WordBlock::Append(SlotIndex slot, const float* values) {
  assert(slot_of_row_.empty() || slot_of_row_.back() < slot);
  assert(slot_of_row_.size() < slot_of_row_.capacity());
  const size_t K = static_cast<size_t>(K_);
  if (half_)
    halves_.AppendFilled([&](Half* out) { FloatsToHalves(values, K, out); });
  else
    floats_.Append(values);
  slot_of_row_.push_back(slot);
}

size_t WordBlock::FindRow(SlotIndex slot) const {
  const auto it = std::lower_bound(slot_of_row_.begin(), slot_of_row_.end(), slot);
  if (it == slot_of_row_.end() || *it != slot) return rows();
  return static_cast<size_t>(it - slot_of_row_.begin());
}

size_t WordBlock::LowerRow(SlotIndex slot) const {
  return static_cast<size_t>(std::lower_bound(slot_of_row_.begin(), slot_of_row_.end(), slot) - slot_of_row_.begin());
}

void WordBlock::CopyRow(size_t r, float* out) const {
  const size_t K = static_cast<size_t>(K_);
  if (half_)
    HalvesToFloats(halves_.Row(r), K, out);
  else
    std::copy_n(floats_.Row(r), K, out);
}

namespace {

// scores[slot_of_row[r]] += dot(row r, query) over [begin, end): the dot products of up to kRun
// contiguous rows into a local buffer first (no store into `scores` can then alias the rows or the
// query inside the kernel), then added to their slots.
template <typename T, typename RowDotFn>
void AddChunkedDots(const RowChunks<T>& chunks, const std::vector<SlotIndex>& slot_of_row, const float* query,
                    int K, size_t begin, size_t end, float* scores, RowDotFn dot) {
  constexpr size_t kRun = 64;
  float run[kRun];
  const size_t stride = static_cast<size_t>(K);
  while (begin < end) {
    const size_t stop = std::min({end, chunks.ChunkEnd(begin), begin + kRun});
    const T* rows = chunks.Row(begin);
    const size_t n = stop - begin;
    for (size_t i = 0; i < n; ++i) run[i] = dot(rows + i * stride, query, K);
    for (size_t i = 0; i < n; ++i) scores[slot_of_row[begin + i]] += run[i];
    begin = stop;
  }
}

}  // namespace

void WordBlock::AddDots(const float* query, size_t begin, size_t end, float* scores) const {
  if (half_)
    AddChunkedDots(halves_, slot_of_row_, query, K_, begin, end, scores,
                   [](const Half* a, const float* b, int K) { return RowDotHalf(a, b, K); });
  else
    AddChunkedDots(floats_, slot_of_row_, query, K_, begin, end, scores,
                   [](const float* a, const float* b, int K) { return FixedOrderDot(a, b, K); });
}

void WordBlock::Compact(const std::vector<SlotIndex>& new_slot) {
  size_t kept = 0;
  for (size_t r = 0; r < rows(); ++r) {
    const SlotIndex renamed = new_slot[slot_of_row_[r]];
    if (renamed == kDeadSlot) continue;
    if (kept != r) {
      if (half_)
        halves_.MoveRowDown(r, kept);
      else
        floats_.MoveRowDown(r, kept);
    }
    slot_of_row_[kept++] = renamed;
  }
  if (half_)
    halves_.Truncate(kept);
  else
    floats_.Truncate(kept);
  slot_of_row_.resize(kept);
  if (2 * slot_of_row_.size() < slot_of_row_.capacity()) slot_of_row_.shrink_to_fit();  // non-binding, non-throwing
}

}  // namespace vpr
