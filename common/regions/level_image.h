// The quantised level image of the region rule (the paper's published code, section III-B): every
// activation a of every map becomes the level L = trunc(a / q); 0 is background.
#pragma once

#include <cstdint>
#include <vector>

#include "cnn/feature_maps.h"

namespace vpr {

// Layout as FeatureMaps: map-major, level[(k*H + r)*W + c]. Labelling (region_labelling.h) marks the
// pixels it has visited by setting their level to 0, so an image is used up by the regions taken out.
struct LevelImage {
  int K = 0;
  int H = 0;
  int W = 0;
  std::vector<int32_t> level;      // K x H x W levels
  std::vector<int32_t> max_level;  // per map, its largest level (at least 0)

  int32_t* map(int k) { return level.data() + static_cast<size_t>(k) * H * W; }
  const int32_t* map(int k) const { return level.data() + static_cast<size_t>(k) * H * W; }
};

// Levels of every map into `out` (its buffers reused: DetectRegions keeps one per thread, so that
// encoding an image does not allocate and free them each time). Throws, naming the map and pixel, on
// a non-finite activation or a level outside the int range (q far too small for these activations),
// and on empty or inconsistent maps or a step that is not a positive number.
void QuantiseLevels(const FeatureMaps& maps, float step, LevelImage& out);

// Number of pixels whose level is at least `min_level` (> 0), over every map.
int64_t CountPixelsAtOrAbove(const LevelImage& levels, int32_t min_level);

}  // namespace vpr
