#include "regions/region_detector.h"

#include <algorithm>
#include <cmath>

#include "regions/level_image.h"
#include "regions/region_labelling.h"
#include "util/check.h"

namespace vpr {

void RegionOptions::Check() const {
  VPR_CHECK(top_n > 0, "regions: N (top_n) must be positive, got ", top_n);
  VPR_CHECK(std::isfinite(step) && step > 0.f, "regions: quantisation step q must be a positive number, got ",
            step);
}

namespace {

bool EnergyOrder(const Region& a, const Region& b) {
  if (a.energy != b.energy) return a.energy > b.energy;
  if (a.map != b.map) return a.map < b.map;
  return a.first_pixel < b.first_pixel;
}

}  // namespace

std::vector<Region> FindAllRegions(const FeatureMaps& maps, float step) {
  LevelImage levels;
  QuantiseLevels(maps, step, levels);
  std::vector<Region> regions;
  regions.reserve(static_cast<size_t>(maps.K) * 8);
  TakeRegionsAtOrAbove(levels, maps, kEveryLevel, regions);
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
  thread_local LevelImage levels;  // ~K*H*W ints, reused by every image this thread encodes
  QuantiseLevels(maps, options.step, levels);
  const size_t N = static_cast<size_t>(options.top_n);
  std::vector<Region> found;
  found.reserve(std::min(2 * N, levels.level.size()));
  // Every activation of a region of level L is larger than every activation of a region of a lower
  // level (trunc(a / q) is monotonic in a), and so is its mean: the N most energetic regions are in
  // the highest levels. Take regions from the top level down until N are out; the rest are never
  // labelled (at the shipped default ~600 of ~4,800 regions are, docs/results.md).
  const int32_t top = *std::max_element(levels.max_level.begin(), levels.max_level.end());
  if (top > 0) {
    // Start at the highest level t with N pixels at or above it: each region holds a pixel, so fewer
    // pixels cannot make N regions. Binary search: the count only falls as t rises.
    int64_t lo = 1, hi = top;
    while (lo < hi) {
      const int64_t mid = lo + (hi - lo + 1) / 2;
      if (CountPixelsAtOrAbove(levels, static_cast<int32_t>(mid)) >= static_cast<int64_t>(N))
        lo = mid;
      else
        hi = mid - 1;
    }
    int64_t t = lo, step = 1;
    while (true) {
      TakeRegionsAtOrAbove(levels, maps, static_cast<int32_t>(t), found);
      if (found.size() >= N || t == 1) break;
      t = std::max<int64_t>(1, t - step);  // one level lower first, then ever larger steps
      step *= 2;
    }
  }
  if (found.size() < N) TakeRegionsAtOrAbove(levels, maps, kEveryLevel, found);  // negative levels
  return SelectTopRegions(std::move(found), options.top_n);
}

}  // namespace vpr
