// The K x H x W activation tensor a CNN layer produces for one image.
#pragma once

#include <cstddef>
#include <vector>

namespace vpr {

// Layout: map-major (K maps, each H x W in row-major order), i.e. at(k, r, c) = data[(k*H + r)*W + c].
// The K values at one position (r, c) form that position's local descriptor (the paper, section III-A).
struct FeatureMaps {
  int K = 0;
  int H = 0;
  int W = 0;
  std::vector<float> data;

  FeatureMaps() = default;
  FeatureMaps(int k, int h, int w) : K(k), H(h), W(w), data(static_cast<size_t>(k) * h * w, 0.f) {}

  float& at(int k, int r, int c) { return data[(static_cast<size_t>(k) * H + r) * W + c]; }
  float at(int k, int r, int c) const { return data[(static_cast<size_t>(k) * H + r) * W + c]; }
  const float* map(int k) const { return data.data() + static_cast<size_t>(k) * H * W; }
};

}  // namespace vpr
