// A faster FindAllRegions, prototyped here to measure the gain before the library adopts it; the
// benchmark checks that it returns exactly the library's regions, field for field and in order.
#pragma once

#include <vector>

#include "cnn/feature_maps.h"
#include "regions/region.h"

namespace vpr::bench {

// Same contract and output as vpr::FindAllRegions (regions in map order, then raster order of their
// first pixel). What differs is only how: a level image with a one-pixel border of level 0 (no bounds
// tests), visited pixels marked by zeroing their level (no stamp array), row/column of a padded index
// from small tables instead of p / W and p % W, and the finiteness check folded into one flag per map.
std::vector<Region> FindAllRegionsPrototype(const FeatureMaps& maps, float step);

// True when both lists hold the same regions in the same order, every field equal.
bool SameRegions(const std::vector<Region>& a, const std::vector<Region>& b);

}  // namespace vpr::bench
