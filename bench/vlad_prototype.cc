#include "vlad_prototype.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "util/check.h"

namespace vpr::bench {

namespace {
void ScaleToUnit(double* v, size_t count) {
  double s = 0.0;
  for (size_t i = 0; i < count; ++i) s += v[i] * v[i];
  if (s <= 0.0) return;
  const double inv = 1.0 / std::sqrt(s);
  for (size_t i = 0; i < count; ++i) v[i] *= inv;
}
}  // namespace

VladDescriptor EncodeVladPrototype(const Vocabulary& vocabulary, const float* features, int n,
                                   const VladOptions& options) {
  options.Check();
  VPR_CHECK(n >= 0, "VLAD: negative feature count");
  const int V = vocabulary.V(), K = vocabulary.K();
  const size_t total = static_cast<size_t>(n) * K;
  bool finite = true;
  for (size_t i = 0; i < total; ++i) finite &= std::isfinite(features[i]);
  if (!finite) {
    const size_t i = std::find_if(features, features + total, [](float v) { return !std::isfinite(v); }) - features;
    Fail("VLAD: regional feature ", i / K, " holds a non-finite value");
  }
  const std::vector<int32_t> assigned = vocabulary.Assign(features, n);

  // Slot of each word in use, in ascending word order (the descriptor's order).
  std::vector<int> slot(V, -1);
  for (int32_t u : assigned) slot[u] = 0;
  VladDescriptor d;
  d.V = V;
  d.K = K;
  for (int u = 0; u < V; ++u)
    if (slot[u] == 0) {
      slot[u] = static_cast<int>(d.words.size());
      d.words.push_back(u);
    }
  // Residuals added in region order, as the library does, so the sums are identical.
  std::vector<double> values(d.words.size() * K, 0.0);
  for (int i = 0; i < n; ++i) {
    const float* f = features + static_cast<size_t>(i) * K;
    const float* c = vocabulary.word(assigned[i]);
    double* s = &values[static_cast<size_t>(slot[assigned[i]]) * K];
    for (int k = 0; k < K; ++k) s[k] += static_cast<double>(f[k]) - c[k];
  }
  if (options.power == 0.5f) {
    for (double& v : values) v = v < 0 ? -std::sqrt(-v) : std::sqrt(v);
  } else if (options.power != 1.0f) {
    const double power = options.power;
    for (double& v : values) v = v < 0 ? -std::pow(-v, power) : std::pow(v, power);
  }
  if (options.normalization == VladNormalization::kIntra)
    for (size_t i = 0; i < d.words.size(); ++i) ScaleToUnit(&values[i * K], K);
  ScaleToUnit(values.data(), values.size());
  d.values.assign(values.begin(), values.end());
  return d;
}

double MaxDifference(const VladDescriptor& a, const VladDescriptor& b) {
  if (a.words != b.words || a.values.size() != b.values.size()) return std::numeric_limits<double>::infinity();
  double m = 0.0;
  for (size_t i = 0; i < a.values.size(); ++i)
    m = std::max(m, static_cast<double>(std::fabs(a.values[i] - b.values[i])));
  return m;
}

}  // namespace vpr::bench
