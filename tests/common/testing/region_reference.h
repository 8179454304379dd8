// The region rule of the paper's section III-B computed the slow, obvious way, as the independent
// route the tests of common/regions/ compare against: levels per pixel, components by union-find over
// the 8 neighbours, energy and box by a raster-order loop over each component's pixels, the top N by
// sorting every region, box sums by adding every position of the box.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <numeric>
#include <string>
#include <tuple>
#include <vector>

#include "cnn/feature_maps.h"
#include "regions/region.h"

namespace vpr::testing {

// Every region of every map, ordered by (map, first pixel).
inline std::vector<Region> ReferenceRegions(const FeatureMaps& m, float q) {
  std::vector<Region> out;
  const int HW = m.H * m.W;
  for (int k = 0; k < m.K; ++k) {
    std::vector<long long> level(HW);
    for (int p = 0; p < HW; ++p) level[p] = static_cast<long long>(std::trunc(m.map(k)[p] / q));
    std::vector<int> parent(HW);
    std::iota(parent.begin(), parent.end(), 0);
    std::function<int(int)> find = [&](int x) { return parent[x] == x ? x : parent[x] = find(parent[x]); };
    for (int r = 0; r < m.H; ++r)
      for (int c = 0; c < m.W; ++c)
        for (int dr = -1; dr <= 1; ++dr)
          for (int dc = -1; dc <= 1; ++dc) {
            const int rr = r + dr, cc = c + dc;
            if (rr < 0 || rr >= m.H || cc < 0 || cc >= m.W) continue;
            const int p = r * m.W + c, n = rr * m.W + cc;
            if (level[p] != 0 && level[p] == level[n]) parent[find(p)] = find(n);
          }
    std::map<int, std::vector<int>> members;  // root -> pixels in raster order
    for (int p = 0; p < HW; ++p)
      if (level[p] != 0) members[find(p)].push_back(p);
    std::vector<Region> in_map;
    for (const auto& entry : members) {
      const std::vector<int>& px = entry.second;
      Region g;
      g.map = k;
      g.first_pixel = px.front();
      g.level = static_cast<int>(level[px.front()]);
      g.pixels = static_cast<int>(px.size());
      g.r0 = m.H, g.c0 = m.W;
      double sum = 0;
      for (int p : px) {
        sum += m.map(k)[p];
        g.r0 = std::min(g.r0, p / m.W), g.r1 = std::max(g.r1, p / m.W + 1);
        g.c0 = std::min(g.c0, p % m.W), g.c1 = std::max(g.c1, p % m.W + 1);
      }
      g.energy = sum / g.pixels;
      in_map.push_back(g);
    }
    std::sort(in_map.begin(), in_map.end(), [](const Region& a, const Region& b) { return a.first_pixel < b.first_pixel; });
    out.insert(out.end(), in_map.begin(), in_map.end());
  }
  return out;
}

// The first n of `regions` by energy descending, then map ascending, then first pixel ascending.
inline std::vector<Region> ReferenceTop(std::vector<Region> regions, int n) {
  std::sort(regions.begin(), regions.end(), [](const Region& a, const Region& b) {
    return std::make_tuple(-a.energy, a.map, a.first_pixel) < std::make_tuple(-b.energy, b.map, b.first_pixel);
  });
  if (static_cast<int>(regions.size()) > n) regions.resize(n);
  return regions;
}

// Row i: for each map k, the sum in double over the positions of regions[i]'s box in raster order,
// rounded once to float.
inline std::vector<float> ReferenceBoxSums(const FeatureMaps& m, const std::vector<Region>& regions) {
  std::vector<float> out;
  for (const Region& g : regions)
    for (int k = 0; k < m.K; ++k) {
      double s = 0;
      for (int r = g.r0; r < g.r1; ++r)
        for (int c = g.c0; c < g.c1; ++c) s += m.at(k, r, c);
      out.push_back(static_cast<float>(s));
    }
  return out;
}

// Every field equal, the energy bit for bit.
inline ::testing::AssertionResult SameRegion(const Region& a, const Region& b) {
  if (a.map == b.map && a.first_pixel == b.first_pixel && a.level == b.level && a.pixels == b.pixels &&
      a.energy == b.energy && a.r0 == b.r0 && a.r1 == b.r1 && a.c0 == b.c0 && a.c1 == b.c1)
    return ::testing::AssertionSuccess();
  auto show = [](const Region& g) {
    char s[200];
    std::snprintf(s, sizeof s, "{map %d, first pixel %d, level %d, %d px, energy %.17g, box [%d,%d)x[%d,%d)}", g.map,
                  g.first_pixel, g.level, g.pixels, g.energy, g.r0, g.r1, g.c0, g.c1);
    return std::string(s);
  };
  return ::testing::AssertionFailure() << show(a) << " vs " << show(b);
}

}  // namespace vpr::testing
