// One region of interest: a maximal 8-connected set of equal non-zero quantised level in one map.
#pragma once

namespace vpr {

struct Region {
  int map = 0;           // index k of the feature map it lies in
  int first_pixel = 0;   // raster index r*W + c of its first pixel (tie-break order)
  int level = 0;         // trunc(a / q), never 0
  int pixels = 0;        // number of pixels
  double energy = 0.0;   // mean of the original activations over its pixels
  int r0 = 0, r1 = 0;    // bounding box rows, half-open [r0, r1)
  int c0 = 0, c1 = 0;    // bounding box columns, half-open [c0, c1)
};

}  // namespace vpr
