#include "regions/region_labelling.h"

#include <algorithm>

namespace vpr {

namespace {

// Takes the region of `start` out of one H x W level map by depth-first search with an explicit stack.
Region TakeRegion(int32_t* level, const float* a, int k, int H, int W, int start, std::vector<int>& stack) {
  const int32_t L = level[start];
  Region reg;
  reg.map = k;
  reg.first_pixel = start;
  reg.level = L;
  reg.r0 = H;
  reg.c0 = W;
  double sum = 0.0;
  stack.clear();
  stack.push_back(start);
  level[start] = 0;
  while (!stack.empty()) {
    const int p = stack.back();
    stack.pop_back();
    const int r = p / W, c = p - r * W;
    sum += a[p];
    ++reg.pixels;
    reg.r0 = std::min(reg.r0, r);
    reg.r1 = std::max(reg.r1, r + 1);
    reg.c0 = std::min(reg.c0, c);
    reg.c1 = std::max(reg.c1, c + 1);
    const int rr0 = std::max(r - 1, 0), rr1 = std::min(r + 1, H - 1);
    const int cc0 = std::max(c - 1, 0), cc1 = std::min(c + 1, W - 1);
    for (int rr = rr0; rr <= rr1; ++rr)
      for (int cc = cc0; cc <= cc1; ++cc) {
        const int q = rr * W + cc;
        if (level[q] == L) {
          level[q] = 0;
          stack.push_back(q);
        }
      }
  }
  reg.energy = sum / reg.pixels;
  return reg;
}

}  // namespace

void TakeRegionsAtOrAbove(LevelImage& levels, const FeatureMaps& maps, int32_t min_level, std::vector<Region>& out) {
  const int H = levels.H, W = levels.W, HW = H * W;
  std::vector<int> stack;
  stack.reserve(HW);
  for (int k = 0; k < levels.K; ++k) {
    // max_level stays an upper bound as pixels are taken (set to 0 <= max_level).
    if (min_level > 0 && levels.max_level[k] < min_level) continue;
    int32_t* level = levels.map(k);
    const float* a = maps.map(k);
    for (int p = 0; p < HW; ++p) {
      if (level[p] != 0 && level[p] >= min_level) out.push_back(TakeRegion(level, a, k, H, W, p, stack));
    }
  }
}

}  // namespace vpr
