#include "regions/region_detector.h"

#include <algorithm>
#include <cmath>

#include "util/check.h"

namespace vpr {

void RegionOptions::Check() const {
  VPR_CHECK(top_n > 0, "regions: N (top_n) must be positive, got ", top_n);
  VPR_CHECK(std::isfinite(step) && step > 0.f, "regions: quantisation step q must be a positive number, got ",
            step);
}

namespace {

// Labels the 8-connected equal-level components of one H x W level image with an explicit stack.
void FindRegionsInMap(const float* a, const int* level, int k, int H, int W, std::vector<int>& visited_stamp,
                      int stamp, std::vector<int>& stack, std::vector<Region>& out) {
  for (int start = 0; start < H * W; ++start) {
    if (level[start] == 0 || visited_stamp[start] == stamp) continue;
    const int L = level[start];
    Region reg;
    reg.map = k;
    reg.first_pixel = start;
    reg.level = L;
    reg.r0 = H;
    reg.c0 = W;
    double sum = 0.0;
    stack.clear();
    stack.push_back(start);
    visited_stamp[start] = stamp;
    while (!stack.empty()) {
      const int p = stack.back();
      stack.pop_back();
      const int r = p / W, c = p % W;
      sum += a[p];
      ++reg.pixels;
      reg.r0 = std::min(reg.r0, r);
      reg.r1 = std::max(reg.r1, r + 1);
      reg.c0 = std::min(reg.c0, c);
      reg.c1 = std::max(reg.c1, c + 1);
      for (int dr = -1; dr <= 1; ++dr) {
        const int rr = r + dr;
        if (rr < 0 || rr >= H) continue;
        for (int dc = -1; dc <= 1; ++dc) {
          const int cc = c + dc;
          if (cc < 0 || cc >= W) continue;
          const int q = rr * W + cc;
          if (visited_stamp[q] != stamp && level[q] == L) {
            visited_stamp[q] = stamp;
            stack.push_back(q);
          }
        }
      }
    }
    reg.energy = sum / reg.pixels;
    out.push_back(reg);
  }
}

bool EnergyOrder(const Region& a, const Region& b) {
  if (a.energy != b.energy) return a.energy > b.energy;
  if (a.map != b.map) return a.map < b.map;
  return a.first_pixel < b.first_pixel;
}

}  // namespace

std::vector<Region> FindAllRegions(const FeatureMaps& maps, float step) {
  VPR_CHECK(maps.K > 0 && maps.H > 0 && maps.W > 0, "regions: empty feature maps (", maps.K, "x", maps.H, "x",
            maps.W, ")");
  VPR_CHECK(maps.data.size() == static_cast<size_t>(maps.K) * maps.H * maps.W,
            "regions: feature map data holds ", maps.data.size(), " values, expected K*H*W");
  VPR_CHECK(std::isfinite(step) && step > 0.f, "regions: quantisation step q must be positive, got ", step);
  const int HW = maps.H * maps.W;
  std::vector<int> level(HW), stamp(HW, -1), stack;
  stack.reserve(HW);
  std::vector<Region> regions;
  regions.reserve(static_cast<size_t>(maps.K) * 8);
  for (int k = 0; k < maps.K; ++k) {
    const float* a = maps.map(k);
    for (int p = 0; p < HW; ++p) {
      VPR_CHECK(std::isfinite(a[p]), "regions: non-finite activation in map ", k, " at pixel ", p);
      // Division, not multiplication by 1/q, so that a level boundary is not moved by 1/q's rounding.
      const float x = std::trunc(a[p] / step);
      // Levels must fit an int; beyond that q is far too small for these activations.
      VPR_CHECK(std::fabs(x) < 2147483520.f, "regions: activation ", a[p], " / q=", step,
                " exceeds the level range; use a larger quantisation step");
      level[p] = static_cast<int>(x);
    }
    FindRegionsInMap(a, level.data(), k, maps.H, maps.W, stamp, k, stack, regions);
  }
  return regions;
}

std::vector<Region> SelectTopRegions(std::vector<Region> regions, int top_n) {
  VPR_CHECK(top_n > 0, "regions: N (top_n) must be positive, got ", top_n);
  if (static_cast<int>(regions.size()) > top_n) {
    std::nth_element(regions.begin(), regions.begin() + top_n, regions.end(), EnergyOrder);
    regions.resize(top_n);
  }
  std::sort(regions.begin(), regions.end(), EnergyOrder);
  return regions;
}

std::vector<Region> DetectRegions(const FeatureMaps& maps, const RegionOptions& options) {
  options.Check();
  return SelectTopRegions(FindAllRegions(maps, options.step), options.top_n);
}

std::vector<float> RegionalFeatures(const FeatureMaps& maps, const std::vector<Region>& regions) {
  const int K = maps.K, H = maps.H, W = maps.W;
  const int W1 = W + 1;
  // Integral image in double, position-major: S[(r*W1 + c)*K + k] = sum of map k over [0,r) x [0,c).
  // Double keeps box sums equal to direct summation to float precision.
  std::vector<double> S(static_cast<size_t>(H + 1) * W1 * K, 0.0);
  for (int r = 0; r < H; ++r) {
    for (int c = 0; c < W; ++c) {
      double* out = &S[(static_cast<size_t>(r + 1) * W1 + (c + 1)) * K];
      const double* up = &S[(static_cast<size_t>(r) * W1 + (c + 1)) * K];
      const double* left = &S[(static_cast<size_t>(r + 1) * W1 + c) * K];
      const double* diag = &S[(static_cast<size_t>(r) * W1 + c) * K];
      const size_t pix = static_cast<size_t>(r) * W + c;
      for (int k = 0; k < K; ++k) {
        out[k] = static_cast<double>(maps.data[static_cast<size_t>(k) * H * W + pix]) + up[k] + left[k] - diag[k];
      }
    }
  }
  std::vector<float> features(regions.size() * static_cast<size_t>(K));
  for (size_t i = 0; i < regions.size(); ++i) {
    const Region& g = regions[i];
    VPR_CHECK(g.r0 >= 0 && g.r0 < g.r1 && g.r1 <= H && g.c0 >= 0 && g.c0 < g.c1 && g.c1 <= W,
              "regions: bounding box [", g.r0, ",", g.r1, ")x[", g.c0, ",", g.c1, ") outside ", H, "x", W);
    const double* a = &S[(static_cast<size_t>(g.r1) * W1 + g.c1) * K];
    const double* b = &S[(static_cast<size_t>(g.r0) * W1 + g.c1) * K];
    const double* c = &S[(static_cast<size_t>(g.r1) * W1 + g.c0) * K];
    const double* d = &S[(static_cast<size_t>(g.r0) * W1 + g.c0) * K];
    float* f = &features[i * K];
    for (int k = 0; k < K; ++k) f[k] = static_cast<float>(a[k] - b[k] - c[k] + d[k]);
  }
  return features;
}

}  // namespace vpr
