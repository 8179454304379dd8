// A Region-VLAD descriptor stored sparsely: only the words some region was assigned to.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vpr {

using WordId = int32_t;

// Dense layout it stands for: V x K, word-major (word u's residual block is values [u*K, (u+1)*K)).
// Stored: `words` sorted ascending and unique, and `values` holding words.size() * K floats, block i
// belonging to words[i].
struct VladDescriptor {
  int V = 0;
  int K = 0;
  std::vector<WordId> words;
  std::vector<float> values;

  bool empty() const { return words.empty(); }
  // Dense V*K copy (tests, benchmarks, interop).
  std::vector<float> ToDense() const;
  // Throws with the reason when the invariants above do not hold (unsorted or out-of-range word
  // ids, wrong value count, non-finite values).
  void Validate() const;
};

// Similarity of two descriptors: their dense dot product, computed over shared words only, word by
// word in ascending order, each word's block by FixedOrderDot (vlad/fixed_order_dot.h): bit for bit
// the score the reference database gives the pair in fp32. Throws when V or K differ.
float Score(const VladDescriptor& a, const VladDescriptor& b);

}  // namespace vpr
