#include "vlad/vlad_encoder.h"

#include <cmath>
#include <vector>

#include "util/check.h"

namespace vpr {

VladNormalization ParseNormalization(const std::string& name) {
  if (name == "global") return VladNormalization::kGlobal;
  if (name == "intra") return VladNormalization::kIntra;
  Fail("unknown VLAD normalisation '", name, "'; use 'global' or 'intra'");
}

std::string ToString(VladNormalization n) { return n == VladNormalization::kGlobal ? "global" : "intra"; }

void VladOptions::Check() const {
  VPR_CHECK(std::isfinite(power) && power > 0.f && power <= 1.f, "VLAD: power gamma must be in (0, 1], got ",
            power);
}

namespace {
// Scales v to unit L2 norm; an all-zero block stays zero (no NaN).
void ScaleToUnit(double* v, size_t count) {
  double s = 0.0;
  for (size_t i = 0; i < count; ++i) s += v[i] * v[i];
  if (s <= 0.0) return;
  const double inv = 1.0 / std::sqrt(s);
  for (size_t i = 0; i < count; ++i) v[i] *= inv;
}
}  // namespace

VladDescriptor EncodeVlad(const Vocabulary& vocabulary, const float* features, int n, const VladOptions& options,
                          bool* all_zero) {
  options.Check();
  VPR_CHECK(n >= 0, "VLAD: negative feature count");
  const int V = vocabulary.V(), K = vocabulary.K();
  for (size_t i = 0; i < static_cast<size_t>(n) * K; ++i)
    VPR_CHECK(std::isfinite(features[i]), "VLAD: regional feature ", i / K, " holds a non-finite value");
  const std::vector<int32_t> assigned = vocabulary.Assign(features, n);

  // Residual sums in double, dense over words (V*K doubles is small); then compact.
  std::vector<double> sums(static_cast<size_t>(V) * K, 0.0);
  std::vector<int> count(V, 0);
  for (int i = 0; i < n; ++i) {
    const int u = assigned[i];
    const float* f = features + static_cast<size_t>(i) * K;
    const float* c = vocabulary.word(u);
    double* s = &sums[static_cast<size_t>(u) * K];
    for (int k = 0; k < K; ++k) s[k] += static_cast<double>(f[k]) - c[k];
    ++count[u];
  }
  VladDescriptor d;
  d.V = V;
  d.K = K;
  std::vector<double> values;  // normalised in double, stored as float
  for (int u = 0; u < V; ++u) {
    if (count[u] == 0) continue;
    d.words.push_back(u);
    const double* s = &sums[static_cast<size_t>(u) * K];
    for (int k = 0; k < K; ++k) {
      const double p = std::pow(std::fabs(s[k]), static_cast<double>(options.power));
      values.push_back(s[k] < 0 ? -p : p);
    }
  }
  if (options.normalization == VladNormalization::kIntra) {
    for (size_t i = 0; i < d.words.size(); ++i) ScaleToUnit(&values[i * K], K);
  }
  ScaleToUnit(values.data(), values.size());
  d.values.assign(values.begin(), values.end());
  if (all_zero) {
    bool zero = true;
    for (double v : values) zero = zero && v == 0.0;
    *all_zero = zero;
  }
  return d;
}

}  // namespace vpr
