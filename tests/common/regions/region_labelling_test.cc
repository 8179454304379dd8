// Taking regions out of a level image (common/regions/region_labelling.h): only those at or above a
// level, their pixels then marked taken (0), a later call with a lower level finding the rest.
#include "regions/region_labelling.h"

#include <gtest/gtest.h>

namespace vpr {
namespace {

// One 3 x 4 map, q = 1:
//   3.5 3.2 0   1.5       levels 3 3 0 1
//   0   0   3.9 -1.5             0 0 3 -1
//   2.5 0   0   -1.25            2 0 0 -1
// Regions: A level 3 {0, 1, 6} (6 touches 1 diagonally), energy (3.5+3.2+3.9)/3; B level 1 {3};
// C level -1 {7, 11}, energy -1.375; D level 2 {8}.
FeatureMaps Map() {
  FeatureMaps m(1, 3, 4);
  m.data = {3.5f, 3.2f, 0, 1.5f, 0, 0, 3.9f, -1.5f, 2.5f, 0, 0, -1.25f};
  return m;
}

TEST(RegionLabelling, TakesLevelsAtOrAboveThenTheRest) {
  const FeatureMaps m = Map();
  LevelImage levels;
  QuantiseLevels(m, 1.f, levels);
  std::vector<Region> out;
  TakeRegionsAtOrAbove(levels, m, 2, out);  // A (level 3) and D (level 2), in raster order of first pixel
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].first_pixel, 0);
  EXPECT_EQ(out[0].level, 3);
  EXPECT_EQ(out[0].pixels, 3);
  EXPECT_DOUBLE_EQ(out[0].energy, (3.5 + static_cast<double>(3.2f) + static_cast<double>(3.9f)) / 3);
  EXPECT_EQ(std::make_tuple(out[0].r0, out[0].r1, out[0].c0, out[0].c1), std::make_tuple(0, 2, 0, 3));
  EXPECT_EQ(out[1].first_pixel, 8);
  EXPECT_EQ(out[1].level, 2);
  // Their pixels are taken; B and C are still there.
  EXPECT_EQ(levels.level, (std::vector<int32_t>{0, 0, 0, 1, 0, 0, 0, -1, 0, 0, 0, -1}));
  TakeRegionsAtOrAbove(levels, m, 2, out);  // nothing left at level >= 2
  EXPECT_EQ(out.size(), 2u);
  TakeRegionsAtOrAbove(levels, m, 1, out);  // B
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[2].first_pixel, 3);
  TakeRegionsAtOrAbove(levels, m, kEveryLevel, out);  // C, the negative level
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[3].first_pixel, 7);
  EXPECT_EQ(out[3].level, -1);
  EXPECT_EQ(out[3].pixels, 2);
  EXPECT_DOUBLE_EQ(out[3].energy, -1.375);
  EXPECT_EQ(std::make_tuple(out[3].r0, out[3].r1, out[3].c0, out[3].c1), std::make_tuple(1, 3, 3, 4));
  EXPECT_EQ(levels.level, std::vector<int32_t>(12, 0));
}

TEST(RegionLabelling, MapsWhoseMaximumIsBelowTheLevelAreSkipped) {
  // Map 1's maximum is 0 (no positive level): a positive threshold finds nothing there, kEveryLevel
  // finds its negative region.
  FeatureMaps m(2, 1, 3);
  m.data = {2.5f, 0, 2.5f, -3.5f, -3.5f, 0};
  LevelImage levels;
  QuantiseLevels(m, 1.f, levels);
  std::vector<Region> out;
  TakeRegionsAtOrAbove(levels, m, 1, out);
  ASSERT_EQ(out.size(), 2u);  // map 0: pixels 0 and 2 are not neighbours
  EXPECT_EQ(out[1].first_pixel, 2);
  TakeRegionsAtOrAbove(levels, m, kEveryLevel, out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[2].map, 1);
  EXPECT_EQ(out[2].pixels, 2);
}

}  // namespace
}  // namespace vpr
