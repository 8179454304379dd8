#include "rerank/region_code.h"

#include <Eigen/Core>
#include <cmath>
#include <set>
#include <tuple>

#include "util/check.h"

namespace vpr {

namespace {

// splitmix64 (Steele, Lea, Flood 2014): a fixed, portable stream of 64-bit values.
uint64_t SplitMix64(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// An approximately Gaussian matrix entry from integers only (the sum of four uniform 16-bit values,
// centred: Irwin-Hall), so the matrix is the same on every machine and compiler. Only directions
// matter for sign codes, so the scale is irrelevant.
float ProjectionEntry(uint64_t& state) {
  const uint64_t x = SplitMix64(state);
  const int64_t sum = static_cast<int64_t>(x & 0xFFFF) + static_cast<int64_t>((x >> 16) & 0xFFFF) +
                      static_cast<int64_t>((x >> 32) & 0xFFFF) + static_cast<int64_t>(x >> 48);
  return static_cast<float>(sum - 2 * 65535);
}

}  // namespace

RegionCoder::RegionCoder(int K, uint64_t seed) : K_(K) {
  VPR_CHECK(K > 0, "region code: feature dimension must be positive, got ", K);
  // Stored k-major (K x bits) so that projecting adds row k to all bits at once: every bit's sum
  // runs over k in the same order however the loop is vectorised.
  projection_.resize(static_cast<size_t>(K) * kRegionCodeBits);
  uint64_t state = seed;
  for (int b = 0; b < kRegionCodeBits; ++b)
    for (int k = 0; k < K; ++k) projection_[static_cast<size_t>(k) * kRegionCodeBits + b] = ProjectionEntry(state);
}

void RegionCoder::Project(const float* features, const std::vector<int>& rows, uint8_t* codes) const {
  // Hellinger rows, then one matrix product with the projection (Eigen's blocked kernel). Kernels
  // differ between CPUs only in rounding, which can flip a bit only for a projection within float
  // rounding of 0. The buffers are kept per thread and only grow: fresh ones (~1 MB a call) cost
  // more in page faults than the product itself (7.2 against 2.5 ms an image, measured).
  thread_local std::vector<float> h_buffer, projected_buffer;
  const int n = static_cast<int>(rows.size());
  h_buffer.resize(static_cast<size_t>(n) * K_);
  projected_buffer.resize(static_cast<size_t>(n) * kRegionCodeBits);
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::Map<RowMajor> h(h_buffer.data(), n, K_);
  for (int i = 0; i < n; ++i) {
    const float* f = features + static_cast<size_t>(rows[i]) * K_;
    double sum = 0.0;
    for (int k = 0; k < K_; ++k) {
      VPR_CHECK(std::isfinite(f[k]), "region code: non-finite feature value (region ", rows[i], ", dimension ", k, ")");
      sum += f[k] > 0.f ? f[k] : 0.f;
    }
    const double inv = sum > 0.0 ? 1.0 / sum : 0.0;
    for (int k = 0; k < K_; ++k) h(i, k) = f[k] > 0.f ? static_cast<float>(std::sqrt(f[k] * inv)) : 0.f;
  }
  const Eigen::Map<const RowMajor> p(projection_.data(), K_, kRegionCodeBits);
  Eigen::Map<RowMajor> projected(projected_buffer.data(), n, kRegionCodeBits);
  projected.noalias() = h * p;
  for (int i = 0; i < n; ++i) {
    uint8_t* code = codes + static_cast<size_t>(i) * kRegionCodeBytes;
    for (int byte = 0; byte < kRegionCodeBytes; ++byte) {
      uint8_t v = 0;
      for (int bit = 0; bit < 8; ++bit) v |= static_cast<uint8_t>(projected(i, byte * 8 + bit) >= 0.f) << bit;
      code[byte] = v;
    }
  }
}

void RegionCoder::EncodeOne(const float* feature, uint8_t* code) const { Project(feature, {0}, code); }

RegionSignature RegionCoder::Encode(const float* features, const std::vector<Region>& regions) const {
  RegionSignature sig;
  sig.code_bytes = kRegionCodeBytes;
  for (size_t i = 0; i < regions.size(); ++i) {
    const Region& g = regions[i];
    VPR_CHECK(g.r0 >= 0 && g.r0 < g.r1 && g.c0 >= 0 && g.c0 < g.c1, "region code: region ", i, " has an empty box (rows ",
              g.r0, "..", g.r1, ", columns ", g.c0, "..", g.c1, ")");
    if (g.r1 > 255 || g.c1 > 255) return RegionSignature{};  // boxes are bytes: no re-ranking for such maps
  }
  // Distinct boxes in energy order of their first region, coded at once.
  std::set<std::tuple<int, int, int, int>> seen;
  std::vector<int> distinct;
  for (size_t i = 0; i < regions.size() && sig.count < kMaxSignatureRegions; ++i) {
    const Region& g = regions[i];
    if (!seen.insert({g.r0, g.r1, g.c0, g.c1}).second) continue;
    sig.boxes.insert(sig.boxes.end(), {static_cast<uint8_t>(g.r0), static_cast<uint8_t>(g.r1),
                                       static_cast<uint8_t>(g.c0), static_cast<uint8_t>(g.c1)});
    distinct.push_back(static_cast<int>(i));
    ++sig.count;
  }
  sig.codes.resize(static_cast<size_t>(sig.count) * kRegionCodeBytes);
  if (sig.count > 0) Project(features, distinct, sig.codes.data());
  return sig;
}

int CodeDistance(const uint8_t* a, const uint8_t* b) {
  int d = 0;
  for (int i = 0; i < kRegionCodeBytes; i += 8) {
    uint64_t x = 0, y = 0;
    for (int j = 0; j < 8; ++j) {
      x |= static_cast<uint64_t>(a[i + j]) << (8 * j);
      y |= static_cast<uint64_t>(b[i + j]) << (8 * j);
    }
    d += __builtin_popcountll(x ^ y);
  }
  return d;
}

}  // namespace vpr
