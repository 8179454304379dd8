// Regions of interest and regional features, the rule of the paper's published code (section III-B):
// per map, level L = trunc(a / q); 8-connected pixels of equal non-zero level form a region; its
// energy is the mean activation; the N most energetic regions over all maps are kept, and each
// becomes the sum of the local descriptors over its bounding box.
#pragma once

#include <vector>

#include "cnn/feature_maps.h"
#include "regions/region.h"

namespace vpr {

struct RegionOptions {
  int top_n = 400;        // regions kept per image (the paper: 200 or 400; 400 measured best, docs/results.md)
  float step = 1.0f;      // quantisation step q of the levels, > 0

  void Check() const;
};

// All regions of all maps, in map order, then raster order of their first pixel. Stateless and
// thread-safe. DetectRegions does not call it: it labels only the levels that can hold the top N.
std::vector<Region> FindAllRegions(const FeatureMaps& maps, float step);

// The first `top_n` regions by energy descending; ties: lower map index, then earlier first pixel.
// Fewer when fewer exist.
std::vector<Region> SelectTopRegions(std::vector<Region> regions, int top_n);

// The same regions, field for field and in the same order, as SelectTopRegions(FindAllRegions(maps,
// q), N). Stateless and thread-safe.
std::vector<Region> DetectRegions(const FeatureMaps& maps, const RegionOptions& options);

// Regional features: row i (K floats) is the sum of the K-dim local descriptors over every position of
// regions[i]'s bounding box, summed in double in raster order and rounded once to float. Returned
// row-major, regions.size() x K.
std::vector<float> RegionalFeatures(const FeatureMaps& maps, const std::vector<Region>& regions);

}  // namespace vpr
