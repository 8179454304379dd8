// Region-VLAD (the paper's section III-C) computed the slow, obvious way, as the independent route
// the tests of common/vlad/ compare against: every distance evaluated in double, residuals summed into
// a dense V x K array, then std::pow and the L2 norms over it.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "vlad/vlad_encoder.h"
#include "vlad/vocabulary.h"

namespace vpr::testing {

// Nearest centroid of each row by ||f - c||^2 summed over k in order in double; ties to the lower index.
inline std::vector<int32_t> BruteNearest(const Vocabulary& vocab, const float* f, int n) {
  std::vector<int32_t> words;
  for (int i = 0; i < n; ++i) {
    double best = std::numeric_limits<double>::infinity();
    int32_t best_u = -1;
    for (int u = 0; u < vocab.V(); ++u) {
      double d = 0;
      for (int k = 0; k < vocab.K(); ++k) {
        const double x = static_cast<double>(f[i * vocab.K() + k]) - static_cast<double>(vocab.word(u)[k]);
        d += x * x;
      }
      if (d < best) best = d, best_u = u;
    }
    words.push_back(best_u);
  }
  return words;
}

struct ReferenceDescriptor {
  std::vector<int32_t> words;  // ascending, the words some feature was assigned to
  std::vector<double> values;  // words.size() x K
};

inline ReferenceDescriptor ReferenceVlad(const Vocabulary& vocab, const float* f, int n, const VladOptions& options) {
  const int V = vocab.V(), K = vocab.K();
  const std::vector<int32_t> assigned = BruteNearest(vocab, f, n);
  std::vector<double> dense(static_cast<size_t>(V) * K, 0.0);
  std::vector<bool> used(V, false);
  for (int i = 0; i < n; ++i) {
    used[assigned[i]] = true;
    for (int k = 0; k < K; ++k)
      dense[assigned[i] * K + k] += static_cast<double>(f[i * K + k]) - static_cast<double>(vocab.word(assigned[i])[k]);
  }
  for (double& v : dense) v = (v < 0 ? -1 : 1) * std::pow(std::fabs(v), static_cast<double>(options.power));
  auto scale = [](double* v, size_t count) {
    double s = 0;
    for (size_t i = 0; i < count; ++i) s += v[i] * v[i];
    if (s > 0)
      for (size_t i = 0; i < count; ++i) v[i] /= std::sqrt(s);
  };
  if (options.normalization == VladNormalization::kIntra)
    for (int u = 0; u < V; ++u) scale(&dense[u * K], K);
  scale(dense.data(), dense.size());  // empty words hold zeros: the same norm as over the used ones
  ReferenceDescriptor d;
  for (int u = 0; u < V; ++u)
    if (used[u]) {
      d.words.push_back(u);
      d.values.insert(d.values.end(), dense.begin() + u * K, dense.begin() + (u + 1) * K);
    }
  return d;
}

// |got - want| within one float spacing at |want| for every value, words equal.
inline ::testing::AssertionResult WithinFloatRounding(const VladDescriptor& got, const ReferenceDescriptor& want) {
  if (got.words != want.words) return ::testing::AssertionFailure() << "words differ";
  if (got.values.size() != want.values.size()) return ::testing::AssertionFailure() << "value counts differ";
  for (size_t i = 0; i < want.values.size(); ++i) {
    const float w = static_cast<float>(std::fabs(want.values[i]));
    const double spacing = std::nextafter(w, std::numeric_limits<float>::infinity()) - w;
    if (std::fabs(got.values[i] - want.values[i]) > spacing)
      return ::testing::AssertionFailure() << "value " << i << ": " << got.values[i] << " vs " << want.values[i];
  }
  return ::testing::AssertionSuccess();
}

}  // namespace vpr::testing
