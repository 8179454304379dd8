#include "regions_prototype.h"

#include <algorithm>
#include <cmath>

#include "util/check.h"

namespace vpr::bench {

std::vector<Region> FindAllRegionsPrototype(const FeatureMaps& maps, float step) {
  VPR_CHECK(maps.K > 0 && maps.H > 0 && maps.W > 0, "regions: empty feature maps (", maps.K, "x", maps.H, "x",
            maps.W, ")");
  VPR_CHECK(maps.data.size() == static_cast<size_t>(maps.K) * maps.H * maps.W,
            "regions: feature map data holds ", maps.data.size(), " values, expected K*H*W");
  VPR_CHECK(std::isfinite(step) && step > 0.f, "regions: quantisation step q must be positive, got ", step);
  const int H = maps.H, W = maps.W, Wp = W + 2, padded = (H + 2) * Wp;
  // Padded level image: the border stays 0, which is never a region's level, so neighbours need no
  // bounds test; a visited pixel is set to 0 for the same reason.
  std::vector<int> level(padded, 0), row(padded), col(padded), stack(padded);
  for (int q = 0; q < padded; ++q) {
    row[q] = q / Wp - 1;
    col[q] = q % Wp - 1;
  }
  // Neighbour order as in the library (dr, then dc, from -1 to 1), so the pixels are summed in the same
  // order and the energies are bit-identical.
  const int offsets[8] = {-Wp - 1, -Wp, -Wp + 1, -1, 1, Wp - 1, Wp, Wp + 1};
  std::vector<Region> regions;
  regions.reserve(static_cast<size_t>(maps.K) * 16);
  for (int k = 0; k < maps.K; ++k) {
    const float* a = maps.map(k);
    bool finite = true;
    for (int r = 0; r < H; ++r) {
      int* out = &level[(r + 1) * Wp + 1];
      const float* in = a + r * W;
      for (int c = 0; c < W; ++c) {
        finite &= std::isfinite(in[c]);
        out[c] = static_cast<int>(std::trunc(in[c] / step));
      }
    }
    if (!finite) {
      const int p = static_cast<int>(std::find_if(a, a + H * W, [](float v) { return !std::isfinite(v); }) - a);
      Fail("regions: non-finite activation in map ", k, " at pixel ", p);
    }
    for (int r = 0; r < H; ++r) {
      for (int c = 0; c < W; ++c) {
        const int start = (r + 1) * Wp + c + 1;
        const int L = level[start];
        if (L == 0) continue;
        Region reg;
        reg.map = k;
        reg.first_pixel = r * W + c;
        reg.level = L;
        reg.r0 = H;
        reg.c0 = W;
        double sum = 0.0;
        int top = 0;
        stack[top++] = start;
        level[start] = 0;
        while (top > 0) {
          const int q = stack[--top];
          const int rr = row[q], cc = col[q];
          sum += a[rr * W + cc];
          ++reg.pixels;
          reg.r0 = std::min(reg.r0, rr);
          reg.r1 = std::max(reg.r1, rr + 1);
          reg.c0 = std::min(reg.c0, cc);
          reg.c1 = std::max(reg.c1, cc + 1);
          for (int o : offsets) {
            if (level[q + o] == L) {
              level[q + o] = 0;
              stack[top++] = q + o;
            }
          }
        }
        reg.energy = sum / reg.pixels;
        regions.push_back(reg);
      }
    }
  }
  return regions;
}

bool SameRegions(const std::vector<Region>& a, const std::vector<Region>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    const Region &x = a[i], &y = b[i];
    if (x.map != y.map || x.first_pixel != y.first_pixel || x.level != y.level || x.pixels != y.pixels ||
        x.energy != y.energy || x.r0 != y.r0 || x.r1 != y.r1 || x.c0 != y.c0 || x.c1 != y.c1)
      return false;
  }
  return true;
}

}  // namespace vpr::bench
