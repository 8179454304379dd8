// Connected-component labelling of a level image (the region rule of the paper's section III-B): a
// region is a maximal 8-connected set of pixels of one map with the same non-zero level.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "cnn/feature_maps.h"
#include "regions/level_image.h"
#include "regions/region.h"

namespace vpr {

// `min_level` that takes every region, negative levels included.
constexpr int32_t kEveryLevel = std::numeric_limits<int32_t>::min();

// Appends to `out` every region of `levels` whose level is at least `min_level`, in map order, then
// raster order of their first pixel, and sets the levels of their pixels to 0 (taken). Energies are
// the means of the activations in `maps`, which `levels` was made from.
//
// A region's energy does not depend on the order its pixels are summed in: its activations all have
// one sign and lie within a factor of about 2 of each other (equal trunc(a / q)), so for fewer than
// 2^27 pixels every partial sum is a multiple of the smallest activation's float ulp and below 2^53
// of those: exact in double.
void TakeRegionsAtOrAbove(LevelImage& levels, const FeatureMaps& maps, int32_t min_level, std::vector<Region>& out);

}  // namespace vpr
