#include "vlad/distinct_rows.h"

#include <cstdint>
#include <cstring>

namespace vpr {

namespace {

// 64-bit hash of a row's bits: 8 independent lanes (vectorised) of xor-multiply over its 32-bit
// words, then folded. Collisions only cost a comparison: equal hashes are confirmed by memcmp.
uint64_t RowHash(const float* row, int K) {
  constexpr int kLanes = 8;
  constexpr uint64_t kMultiplier = 0x9E3779B97F4A7C15ull;
  uint64_t lane[kLanes];
  for (int l = 0; l < kLanes; ++l) lane[l] = static_cast<uint64_t>(l + 1);
  uint32_t bits[kLanes];
  int k = 0;
  for (; k + kLanes <= K; k += kLanes) {
    std::memcpy(bits, row + k, sizeof bits);
    for (int l = 0; l < kLanes; ++l) lane[l] = (lane[l] ^ bits[l]) * kMultiplier;
  }
  uint64_t h = static_cast<uint64_t>(K);
  for (; k < K; ++k) {
    uint32_t b;
    std::memcpy(&b, row + k, sizeof b);
    h = (h ^ b) * kMultiplier;
  }
  for (uint64_t v : lane) h = (h ^ (v >> 29) ^ v) * kMultiplier;
  return h ^ (h >> 32);
}

}  // namespace

DistinctRows FindDistinctRows(const float* rows, int n, int K) {
  DistinctRows out;
  out.of.resize(n);
  if (n == 0) return out;
  const size_t row_bytes = static_cast<size_t>(K) * sizeof(float);
  // Open addressing, at most half full; a slot holds a distinct row's index in `first`.
  size_t size = 1;
  while (size < 2 * static_cast<size_t>(n)) size *= 2;
  std::vector<int> slot(size, -1);
  std::vector<uint64_t> hash_of_distinct;
  for (int i = 0; i < n; ++i) {
    const float* row = rows + static_cast<size_t>(i) * K;
    const uint64_t h = RowHash(row, K);
    size_t at = h & (size - 1);
    int found = -1;
    for (; slot[at] >= 0; at = (at + 1) & (size - 1)) {
      const int j = slot[at];
      if (hash_of_distinct[j] == h && std::memcmp(row, rows + static_cast<size_t>(out.first[j]) * K, row_bytes) == 0) {
        found = j;
        break;
      }
    }
    if (found < 0) {
      found = static_cast<int>(out.first.size());
      slot[at] = found;
      out.first.push_back(i);
      hash_of_distinct.push_back(h);
    }
    out.of[i] = found;
  }
  return out;
}

}  // namespace vpr
