// Helpers shared by the tests of common/db/: random sparse VLAD descriptors, an independent dense
// dot product (in double), and small conveniences for search results.
#pragma once

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "db/reference_database.h"
#include "vlad/vlad_descriptor.h"

namespace vpr::testing {

// `n_words` distinct words of V (sorted), each with K values drawn from N(0, 1).
inline VladDescriptor RandomDescriptor(std::mt19937& rng, int V, int K, int n_words) {
  std::vector<WordId> all(V);
  std::iota(all.begin(), all.end(), 0);
  std::shuffle(all.begin(), all.end(), rng);
  VladDescriptor d;
  d.V = V;
  d.K = K;
  d.words.assign(all.begin(), all.begin() + n_words);
  std::sort(d.words.begin(), d.words.end());
  std::normal_distribution<float> normal;
  d.values.resize(static_cast<size_t>(n_words) * K);
  for (float& v : d.values) v = normal(rng);
  return d;
}

// The identity of frame `frame` of `source` (the other fields at their defaults).
inline ReferenceInfo ReferenceAt(const std::string& source, int64_t frame, int64_t stamp_ns = 0) {
  ReferenceInfo info;
  info.source = source;
  info.frame = frame;
  info.stamp_ns = stamp_ns;
  return info;
}

// The dense V x K array a descriptor stands for, in double, built here rather than with ToDense.
inline std::vector<double> DenseOf(const VladDescriptor& d) {
  std::vector<double> dense(static_cast<size_t>(d.V) * d.K, 0.0);
  for (size_t i = 0; i < d.words.size(); ++i)
    for (int k = 0; k < d.K; ++k) dense[static_cast<size_t>(d.words[i]) * d.K + k] = d.values[i * d.K + k];
  return dense;
}

// Dot product of the dense arrays (sum_abs, when given, receives sum |a_i * b_i|: the scale of the
// float rounding error any order of summation can make).
inline double DenseDot(const VladDescriptor& a, const VladDescriptor& b, double* sum_abs = nullptr) {
  const std::vector<double> x = DenseOf(a), y = DenseOf(b);
  double dot = 0.0, abs = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    dot += x[i] * y[i];
    abs += std::fabs(x[i] * y[i]);
  }
  if (sum_abs) *sum_abs = abs;
  return dot;
}

// A valid region signature of `count` regions with `code_bytes`-byte random codes and random
// non-empty boxes within a 13 x 13 map.
inline RegionSignature RandomRegions(std::mt19937& rng, int count, int code_bytes) {
  RegionSignature s;
  s.count = count;
  s.code_bytes = code_bytes;
  std::uniform_int_distribution<int> cell(0, 12), byte(0, 255);
  for (int i = 0; i < count; ++i) {
    const int r0 = cell(rng), c0 = cell(rng);
    const int r1 = r0 + 1 + cell(rng) % (13 - r0), c1 = c0 + 1 + cell(rng) % (13 - c0);
    for (int v : {r0, r1, c0, c1}) s.boxes.push_back(static_cast<uint8_t>(v));
  }
  for (int i = 0; i < count * code_bytes; ++i) s.codes.push_back(static_cast<uint8_t>(byte(rng)));
  return s;
}

inline SearchParams TopK(int k) {
  SearchParams params;
  params.k = k;
  return params;
}

inline std::vector<ReferenceId> IdsOf(const std::vector<Match>& matches) {
  std::vector<ReferenceId> ids;
  for (const Match& m : matches) ids.push_back(m.id);
  return ids;
}

// Float rounding allowance for a score whose terms sum to `sum_abs` in magnitude.
inline double ScoreTolerance(double sum_abs) { return 1e-5 * sum_abs + 1e-6; }

}  // namespace vpr::testing
