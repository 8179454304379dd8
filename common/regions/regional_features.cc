// RegionalFeatures (declared in regions/region_detector.h): box sums of the local descriptors.
#include <algorithm>

#include "regions/region_detector.h"
#include "util/check.h"

namespace vpr {

std::vector<float> RegionalFeatures(const FeatureMaps& maps, const std::vector<Region>& regions) {
  const int K = maps.K, H = maps.H, W = maps.W, HW = H * W;
  for (const Region& g : regions)
    VPR_CHECK(g.r0 >= 0 && g.r0 < g.r1 && g.r1 <= H && g.c0 >= 0 && g.c0 < g.c1 && g.c1 <= W,
              "regions: bounding box [", g.r0, ",", g.r1, ")x[", g.c0, ",", g.c1, ") outside ", H, "x", W);
  if (regions.empty()) return {};
  VPR_CHECK(maps.data.size() == static_cast<size_t>(K) * HW, "regions: feature map data holds ", maps.data.size(),
            " values, expected K*H*W");
  // The local descriptors position-major (HW x K), so that a box sum adds K contiguous floats per
  // position; one buffer per thread, reused by every image it encodes. Transposed a block of maps at
  // a time, so the rows being read stay in L1.
  constexpr int kMapBlock = 64;
  thread_local std::vector<float> local;
  local.resize(static_cast<size_t>(HW) * K);
  for (int k0 = 0; k0 < K; k0 += kMapBlock) {
    const int k1 = std::min(K, k0 + kMapBlock);
    for (int p = 0; p < HW; ++p) {
      float* out = &local[static_cast<size_t>(p) * K];
      for (int k = k0; k < k1; ++k) out[k] = maps.data[static_cast<size_t>(k) * HW + p];
    }
  }
  // Each box summed directly in double, positions in raster order. Boxes are small (2-3 positions on
  // average at the shipped default), so this is cheaper than an integral image and is the float
  // nearest the exact box sum whenever the double sum is exact.
  std::vector<float> features(regions.size() * static_cast<size_t>(K));
  std::vector<double> sum(K);
  for (size_t i = 0; i < regions.size(); ++i) {
    const Region& g = regions[i];
    std::fill(sum.begin(), sum.end(), 0.0);
    for (int r = g.r0; r < g.r1; ++r)
      for (int c = g.c0; c < g.c1; ++c) {
        const float* x = &local[static_cast<size_t>(r * W + c) * K];
        for (int k = 0; k < K; ++k) sum[k] += x[k];
      }
    float* f = &features[i * K];
    for (int k = 0; k < K; ++k) f[k] = static_cast<float>(sum[k]);
  }
  return features;
}

}  // namespace vpr
