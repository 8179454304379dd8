#include "vlad/vlad_descriptor.h"

#include <algorithm>
#include <cmath>

#include "util/check.h"
#include "vlad/fixed_order_dot.h"

namespace vpr {

std::vector<float> VladDescriptor::ToDense() const {
  std::vector<float> dense(static_cast<size_t>(V) * K, 0.f);
  for (size_t i = 0; i < words.size(); ++i)
    std::copy_n(values.begin() + i * K, K, dense.begin() + static_cast<size_t>(words[i]) * K);
  return dense;
}

void VladDescriptor::Validate() const {
  VPR_CHECK(V > 0 && K > 0, "VLAD descriptor: V and K must be positive, got V=", V, " K=", K);
  VPR_CHECK(values.size() == words.size() * static_cast<size_t>(K), "VLAD descriptor: ", values.size(),
            " values for ", words.size(), " words of K=", K, " (expected ", words.size() * K, ")");
  for (size_t i = 0; i < words.size(); ++i) {
    VPR_CHECK(words[i] >= 0 && words[i] < V, "VLAD descriptor: word id ", words[i], " out of range [0, ", V, ")");
    VPR_CHECK(i == 0 || words[i - 1] < words[i], "VLAD descriptor: word ids not strictly ascending at position ", i,
              " (", words[i - 1], " then ", words[i], ")");
  }
  for (size_t i = 0; i < values.size(); ++i)
    VPR_CHECK(std::isfinite(values[i]), "VLAD descriptor: non-finite value at index ", i);
}

float Score(const VladDescriptor& a, const VladDescriptor& b) {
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
      total += FixedOrderDot(&a.values[i * K], &b.values[j * K], K);
      ++i;
      ++j;
    }
  }
  return total;
}

}  // namespace vpr
