// The dot product of two K-float rows in one fixed order, shared by everything that scores VLAD blocks
// so that the same two rows always give the same float, wherever they are stored.
#pragma once

namespace vpr {

// 32 interleaved partial sums (lane l takes k = l, l + 32, ...), reduced pairwise (lane l += lane
// l + 16, then l + 8, 4, 2, 1), then the K % 32 tail added in order. Independent lanes let the compiler
// vectorise it without -ffast-math; a single chain of dependent adds runs at one add per FP latency.
// db/word_block.cc scores fp32 rows with it (and half rows in the same order), so Score() equals the
// database's fp32 scores bit for bit (tests/common/vlad/vlad_descriptor_test.cc checks it): the same source with the same flags
// also makes the same choice of fusing a * b + acc into one rounding (-ffp-contract, -march).
inline float FixedOrderDot(const float* a, const float* b, int K) {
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

}  // namespace vpr
