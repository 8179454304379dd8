#include "score_prototype.h"

#include "util/check.h"

namespace vpr::bench {

namespace {
constexpr int kLanes = 16;  // one AVX-512 register of floats, two AVX2 registers

float Dot(const float* x, const float* y, int K) {
  float lane[kLanes] = {};
  int k = 0;
  for (; k + kLanes <= K; k += kLanes)
    for (int l = 0; l < kLanes; ++l) lane[l] += x[k + l] * y[k + l];
  float s = 0.f;
  for (; k < K; ++k) s += x[k] * y[k];
  for (float v : lane) s += v;
  return s;
}
}  // namespace

float ScorePrototype(const VladDescriptor& a, const VladDescriptor& b) {
  VPR_CHECK(a.V == b.V && a.K == b.K, "score: descriptors of different shape (V=", a.V, " K=", a.K, " vs V=", b.V,
            " K=", b.K, ")");
  const int K = a.K;
  float total = 0.f;
  size_t i = 0, j = 0;
  while (i < a.words.size() && j < b.words.size()) {
    if (a.words[i] < b.words[j]) {
      ++i;
    } else if (b.words[j] < a.words[i]) {
      ++j;
    } else {
      total += Dot(&a.values[i * K], &b.values[j * K], K);
      ++i;
      ++j;
    }
  }
  return total;
}

}  // namespace vpr::bench
