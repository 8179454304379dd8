#include "vlad/vlad_encoder.h"

#include <algorithm>
#include <cmath>
#include <limits>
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

// Signed power sign(s)|s|^gamma of every value; sqrt for the default gamma = 0.5 (correctly rounded,
// and ~10x cheaper than std::pow, which it equals to the last bit or one double ulp).
void SignedPower(std::vector<double>& values, float power) {
  if (power == 1.0f) return;
  if (power == 0.5f) {
    for (double& v : values) {
      const double root = std::sqrt(std::fabs(v));
      v = v < 0 ? -root : root;
    }
    return;
  }
  const double gamma = power;
  for (double& v : values) v = v < 0 ? -std::pow(-v, gamma) : std::pow(v, gamma);
}

}  // namespace

VladDescriptor EncodeVlad(const Vocabulary& vocabulary, const float* features, int n, const VladOptions& options,
                          bool* all_zero) {
  options.Check();
  VPR_CHECK(n >= 0, "VLAD: negative feature count");
  const int V = vocabulary.V(), K = vocabulary.K();
  const size_t total = static_cast<size_t>(n) * K;
  // One flag, not a check per value, keeps the loop vectorised; |x| <= max is false for NaN and inf.
  int non_finite = 0;
  for (size_t i = 0; i < total; ++i) non_finite |= !(std::fabs(features[i]) <= std::numeric_limits<float>::max());
  if (non_finite) {
    const size_t i = std::find_if(features, features + total, [](float v) { return !std::isfinite(v); }) - features;
    Fail("VLAD: regional feature ", i / K, " holds a non-finite value");
  }
  const std::vector<int32_t> assigned = vocabulary.Assign(features, n);

  // The block of each word in use, in ascending word order (the descriptor's order).
  VladDescriptor d;
  d.V = V;
  d.K = K;
  std::vector<int> block(V, -1);
  for (int32_t u : assigned) block[u] = 0;
  for (int u = 0; u < V; ++u)
    if (block[u] == 0) {
      block[u] = static_cast<int>(d.words.size());
      d.words.push_back(u);
    }
  // Residual sums in double, region by region (the order fixes the rounding), into the used blocks
  // only; then normalised in double and stored as float.
  std::vector<double> values(d.words.size() * K, 0.0);
  for (int i = 0; i < n; ++i) {
    const float* f = features + static_cast<size_t>(i) * K;
    const float* c = vocabulary.word(assigned[i]);
    double* s = &values[static_cast<size_t>(block[assigned[i]]) * K];
    for (int k = 0; k < K; ++k) s[k] += static_cast<double>(f[k]) - c[k];
  }
  SignedPower(values, options.power);
  if (options.normalization == VladNormalization::kIntra) {
    for (size_t i = 0; i < d.words.size(); ++i) ScaleToUnit(&values[i * K], K);
  }
  ScaleToUnit(values.data(), values.size());
  d.values.assign(values.begin(), values.end());
  if (all_zero) *all_zero = std::all_of(values.begin(), values.end(), [](double v) { return v == 0.0; });
  return d;
}

}  // namespace vpr
