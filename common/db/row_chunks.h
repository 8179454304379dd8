// Rows of K values (float or binary16) in fixed-size chunks: appending never moves the rows already
// stored (a vector that doubles copies its whole block, under the store's exclusive lock, and holds
// up to twice the memory it needs), while each chunk is still one contiguous run for a query to
// stream. The first chunk grows geometrically up to the chunk size, so a small store stays small.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace vpr {

// Thread-safety: none of its own (the owning store's lock).
template <typename T>
class RowChunks {
 public:
  // Chunks hold this many bytes of rows (at least one row).
  static constexpr size_t kChunkBytes = size_t{256} << 10;

  explicit RowChunks(size_t K) : K_(K), rows_per_chunk_(std::max<size_t>(1, kChunkBytes / (K * sizeof(T)))) {}

  size_t rows() const { return rows_; }
  size_t rows_per_chunk() const { return rows_per_chunk_; }
  const T* Row(size_t r) const { return chunks_[r / rows_per_chunk_].data() + (r % rows_per_chunk_) * K_; }
  T* Row(size_t r) { return chunks_[r / rows_per_chunk_].data() + (r % rows_per_chunk_) * K_; }
  // Rows [r, end of r's chunk) are contiguous from Row(r).
  size_t ChunkEnd(size_t r) const { return (r / rows_per_chunk_ + 1) * rows_per_chunk_; }

  // Room for one more row; the only step of an append that allocates (and so can throw).
  void ReserveOneMore() {
    const size_t chunk = rows_ / rows_per_chunk_;
    const size_t need = (rows_ % rows_per_chunk_ + 1) * K_;  // values the chunk of the new row must hold
    if (chunk == chunks_.size()) {
      std::vector<T> fresh;
      fresh.reserve(chunk == 0 ? std::min(need * 8, rows_per_chunk_ * K_) : rows_per_chunk_ * K_);
      chunks_.push_back(std::move(fresh));
    } else if (need > chunks_[chunk].capacity()) {
      chunks_[chunk].reserve(std::min(std::max(need, 2 * chunks_[chunk].capacity()), rows_per_chunk_ * K_));
    }
  }
  // Appends a copy of K values; requires ReserveOneMore() first (within capacity: no allocation).
  void Append(const T* values) {
    std::vector<T>& chunk = chunks_[rows_ / rows_per_chunk_];
    chunk.insert(chunk.end(), values, values + K_);
    ++rows_;
  }
  // Appends a row of K values made by `fill(destination)` (zeroed first); requires ReserveOneMore().
  template <typename Fill>
  void AppendFilled(Fill fill) {
    std::vector<T>& chunk = chunks_[rows_ / rows_per_chunk_];
    const size_t at = chunk.size();
    chunk.resize(at + K_);
    fill(chunk.data() + at);
    ++rows_;
  }

  // Compaction, neither allocating nor throwing: copy row `from` over row `to` (to < from), then
  // keep the first `rows` rows, freeing the chunks no longer needed.
  void MoveRowDown(size_t from, size_t to) { std::copy_n(Row(from), K_, Row(to)); }
  void Truncate(size_t rows) {
    rows_ = std::min(rows, rows_);
    const size_t chunks = (rows_ + rows_per_chunk_ - 1) / rows_per_chunk_;
    chunks_.resize(chunks);  // shrinking: no allocation
    if (chunks > 0) chunks_.back().resize((rows_ - (chunks - 1) * rows_per_chunk_) * K_);
    if (chunks == 1 && 2 * chunks_[0].size() < chunks_[0].capacity()) chunks_[0].shrink_to_fit();  // non-binding
  }

  size_t memory_bytes() const {
    size_t bytes = chunks_.capacity() * sizeof(std::vector<T>);
    for (const std::vector<T>& c : chunks_) bytes += c.capacity() * sizeof(T);
    return bytes;
  }

 private:
  size_t K_;
  size_t rows_per_chunk_;
  std::vector<std::vector<T>> chunks_;
  size_t rows_ = 0;
};

}  // namespace vpr
