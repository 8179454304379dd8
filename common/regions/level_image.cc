#include "regions/level_image.h"

#include <algorithm>
#include <cmath>

#include "util/check.h"

namespace vpr {

namespace {

// Levels must fit an int32: 2147483520 is the largest float below 2^31.
constexpr float kLevelLimit = 2147483520.f;

// Division, not multiplication by 1/q, so that a level boundary is not moved by 1/q's rounding.
inline float Quotient(float a, float step) { return std::trunc(a / step); }

// Called once the fast pass has seen a bad value: finds the first one in map, then pixel order and
// throws the message for it.
[[noreturn]] void FailOnFirstBadActivation(const FeatureMaps& maps, float step) {
  const int HW = maps.H * maps.W;
  for (int k = 0; k < maps.K; ++k) {
    const float* a = maps.map(k);
    for (int p = 0; p < HW; ++p) {
      VPR_CHECK(std::isfinite(a[p]), "regions: non-finite activation in map ", k, " at pixel ", p);
      VPR_CHECK(std::fabs(Quotient(a[p], step)) < kLevelLimit, "regions: activation ", a[p], " / q=", step,
                " exceeds the level range; use a larger quantisation step");
    }
  }
  Fail("regions: internal error: a bad activation was seen but not found again");
}

}  // namespace

void QuantiseLevels(const FeatureMaps& maps, float step, LevelImage& out) {
  VPR_CHECK(maps.K > 0 && maps.H > 0 && maps.W > 0, "regions: empty feature maps (", maps.K, "x", maps.H, "x",
            maps.W, ")");
  VPR_CHECK(maps.data.size() == static_cast<size_t>(maps.K) * maps.H * maps.W,
            "regions: feature map data holds ", maps.data.size(), " values, expected K*H*W");
  VPR_CHECK(std::isfinite(step) && step > 0.f, "regions: quantisation step q must be positive, got ", step);
  out.K = maps.K;
  out.H = maps.H;
  out.W = maps.W;
  const int HW = maps.H * maps.W;
  out.level.resize(maps.data.size());
  out.max_level.assign(maps.K, 0);
  // One flag instead of a check per pixel keeps the loop branch-free (vectorised); |x| < limit is
  // false for NaN and infinity as well, so it also catches non-finite activations.
  bool all_good = true;
  for (int k = 0; k < maps.K; ++k) {
    const float* a = maps.map(k);
    int32_t* level = out.map(k);
    int32_t max_level = 0;
    bool good = true;
    for (int p = 0; p < HW; ++p) {
      const float x = Quotient(a[p], step);
      const bool in_range = std::fabs(x) < kLevelLimit;
      good &= in_range;
      level[p] = in_range ? static_cast<int32_t>(x) : 0;
      max_level = std::max(max_level, level[p]);
    }
    all_good &= good;
    out.max_level[k] = max_level;
  }
  if (!all_good) FailOnFirstBadActivation(maps, step);
}

int64_t CountPixelsAtOrAbove(const LevelImage& levels, int32_t min_level) {
  const int HW = levels.H * levels.W;
  int64_t count = 0;
  for (int k = 0; k < levels.K; ++k) {
    if (levels.max_level[k] < min_level) continue;
    const int32_t* level = levels.map(k);
    int32_t in_map = 0;
    for (int p = 0; p < HW; ++p) in_map += level[p] >= min_level;
    count += in_map;
  }
  return count;
}

}  // namespace vpr
