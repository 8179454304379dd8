// The quantised level image (common/regions/level_image.h): L = trunc(a / q) per pixel, the per-map
// maximum, pixel counts at or above a level, and the refusal of values that have no level.
#include "regions/level_image.h"

#include <gtest/gtest.h>

#include <limits>

#include "testing/test_support.h"

namespace vpr {
namespace {

// K = 2, H = 2, W = 3. With q = 0.5:
//   map 0:  1.2 -0.7  0.49      levels  2 -1  0      max 6
//           3.0  0.5 -2.6               6  1 -5
//   map 1:  0.2  0.1 -0.3               0  0  0      max 0 (no positive level)
//          -1.1  0.0  0.4              -2  0  0
FeatureMaps Maps() {
  FeatureMaps m(2, 2, 3);
  m.data = {1.2f, -0.7f, 0.49f, 3.0f, 0.5f, -2.6f, 0.2f, 0.1f, -0.3f, -1.1f, 0.0f, 0.4f};
  return m;
}

TEST(LevelImage, LevelsAndMaximaByHand) {
  LevelImage levels;
  QuantiseLevels(Maps(), 0.5f, levels);
  EXPECT_EQ(levels.K, 2);
  EXPECT_EQ(levels.H, 2);
  EXPECT_EQ(levels.W, 3);
  EXPECT_EQ(levels.level, (std::vector<int32_t>{2, -1, 0, 6, 1, -5, 0, 0, 0, -2, 0, 0}));
  EXPECT_EQ(levels.max_level, (std::vector<int32_t>{6, 0}));
  EXPECT_EQ(levels.map(1)[3], -2);
}

TEST(LevelImage, ReusedImageIsOverwritten) {
  // A second, smaller image into the same LevelImage: its own levels only, no stale ones.
  LevelImage levels;
  QuantiseLevels(Maps(), 0.5f, levels);
  FeatureMaps small(1, 1, 2);
  small.data = {7.9f, -0.2f};
  QuantiseLevels(small, 2.0f, levels);  // 7.9 / 2 = 3.95 -> 3; -0.1 -> 0
  EXPECT_EQ(levels.K, 1);
  EXPECT_EQ(levels.level, (std::vector<int32_t>{3, 0}));
  EXPECT_EQ(levels.max_level, (std::vector<int32_t>{3}));
}

TEST(LevelImage, CountsPixelsAtOrAboveALevel) {
  LevelImage levels;
  QuantiseLevels(Maps(), 0.5f, levels);
  // Positive levels: 2, 6, 1 (map 0).
  EXPECT_EQ(CountPixelsAtOrAbove(levels, 1), 3);
  EXPECT_EQ(CountPixelsAtOrAbove(levels, 2), 2);
  EXPECT_EQ(CountPixelsAtOrAbove(levels, 3), 1);
  EXPECT_EQ(CountPixelsAtOrAbove(levels, 6), 1);
  EXPECT_EQ(CountPixelsAtOrAbove(levels, 7), 0);
}

TEST(LevelImage, RefusesWhatHasNoLevel) {
  LevelImage levels;
  FeatureMaps m = Maps();
  m.data[8] = std::numeric_limits<float>::quiet_NaN();  // map 1, pixel 2
  EXPECT_VPR_ERROR(QuantiseLevels(m, 0.5f, levels), "non-finite activation in map 1 at pixel 2");
  m.data[8] = 0.f;
  m.data[4] = std::numeric_limits<float>::infinity();  // map 0, pixel 4
  EXPECT_VPR_ERROR(QuantiseLevels(m, 0.5f, levels), "non-finite activation in map 0 at pixel 4");
  m.data[4] = 2e9f;  // 2e9 / 0.5 = 4e9: beyond int32
  EXPECT_VPR_ERROR(QuantiseLevels(m, 0.5f, levels), "exceeds the level range");
  m.data[4] = 1e9f;  // 2e9: still an int32
  QuantiseLevels(m, 0.5f, levels);
  EXPECT_EQ(levels.level[4], 2000000000);
  EXPECT_VPR_ERROR(QuantiseLevels(Maps(), 0.f, levels), "q must be positive");
  EXPECT_VPR_ERROR(QuantiseLevels(Maps(), std::numeric_limits<float>::infinity(), levels), "q must be positive");
  EXPECT_VPR_ERROR(QuantiseLevels(FeatureMaps(), 1.f, levels), "empty feature maps");
}

}  // namespace
}  // namespace vpr
