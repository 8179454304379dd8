// One visual word's slice of the reference database: the K-value residual rows of every reference
// that holds the word, stored contiguously so a query word is scored by one pass over one block.
// Rows are float32, or IEEE binary16 when the store was made with half_precision (half the bytes a
// query streams; widened exactly inside the dot product, so only the storage rounding differs).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "db/half_float.h"
#include "db/row_chunks.h"

namespace vpr {

// Dense index of a reference inside a store (its position in insertion order, renumbered by
// compaction); distinct from the ReferenceId users see.
using SlotIndex = uint32_t;
constexpr SlotIndex kDeadSlot = UINT32_MAX;

// Layout: row r (K floats, or K halves in half precision, in chunks: db/row_chunks.h) is owned by
// slot_of_row[r]; rows in strictly ascending slot order (appends come in slot order and compaction
// keeps it), which makes FindRow a binary search.
// Thread-safety: none of its own; the owning store's lock makes const calls concurrent-safe.
class WordBlock {
 public:
  WordBlock(int K, bool half_precision)
      : K_(K), half_(half_precision), floats_(static_cast<size_t>(K)), halves_(static_cast<size_t>(K)) {}

  size_t rows() const { return slot_of_row_.size(); }
  SlotIndex slot(size_t row) const { return slot_of_row_[row]; }
  bool half_precision() const { return half_; }
  // Bytes one row occupies (what a query streams per row).
  size_t row_bytes() const { return static_cast<size_t>(K_) * (half_ ? sizeof(Half) : sizeof(float)); }
  // Row r as K floats into `out` (exact: a half row widens without rounding).
  void CopyRow(size_t r, float* out) const;

  // Makes room for one more row, growing geometrically; the only step of an append that can throw,
  // so a store can reserve every block before changing any.
  void ReserveOneMore();
  // Appends a row (rounded to nearest-even in half precision); requires ReserveOneMore() first and `slot` above every slot already here.
  void Append(SlotIndex slot, const float* values);
  // Row of `slot`, or rows() when the slot has no row here.
  size_t FindRow(SlotIndex slot) const;

  // First row whose slot is >= `slot` (rows() when none): where a slot range starts in this block.
  size_t LowerRow(SlotIndex slot) const;

  // scores[slot(r)] += <row r, query> for rows [begin, end). Each dot product is summed in a fixed
  // order that depends only on the two vectors (not on the row's position or address), so equal
  // descriptors always score bit-identically and results do not change with threads or compaction.
  void AddDots(const float* query, size_t begin, size_t end, float* scores) const;

  // Drops the rows of slots mapped to kDeadSlot and renumbers the rest (`new_slot[old]`), keeping
  // the order; frees memory when the block shrank to less than half its capacity.
  void Compact(const std::vector<SlotIndex>& new_slot);

  size_t memory_bytes() const {
    return floats_.memory_bytes() + halves_.memory_bytes() + slot_of_row_.capacity() * sizeof(SlotIndex);
  }

 private:
  int K_;
  bool half_;
  RowChunks<float> floats_;  // float32 rows (empty in half precision)
  RowChunks<Half> halves_;   // binary16 rows (empty in float precision)
  std::vector<SlotIndex> slot_of_row_;
};

}  // namespace vpr
