// Regions of interest (common/regions/region_detector.h): the quantisation rule L = trunc(a / q), 8-connected
// equal-level components, mean energy, the energy order with its tie-breaks, and box-sum regional features.
// Expected values are worked out by hand in the comments.
#include "regions/region_detector.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "testing/test_support.h"

namespace vpr {
namespace {

// One map (K = 1) from its rows.
FeatureMaps OneMap(const std::vector<std::vector<float>>& rows) {
  FeatureMaps m(1, static_cast<int>(rows.size()), static_cast<int>(rows[0].size()));
  for (int r = 0; r < m.H; ++r)
    for (int c = 0; c < m.W; ++c) m.at(0, r, c) = rows[r][c];
  return m;
}

// Regions sorted by (map, first pixel), so tests can index the result of FindAllRegions.
std::vector<Region> ByPosition(std::vector<Region> regions) {
  std::sort(regions.begin(), regions.end(),
            [](const Region& a, const Region& b) { return std::tie(a.map, a.first_pixel) < std::tie(b.map, b.first_pixel); });
  return regions;
}

void ExpectBox(const Region& g, int r0, int r1, int c0, int c1) {
  EXPECT_EQ(g.r0, r0);
  EXPECT_EQ(g.r1, r1);
  EXPECT_EQ(g.c0, c0);
  EXPECT_EQ(g.c1, c1);
}

TEST(RegionDetector, LevelIsTruncationTowardZero) {
  // q = 1: -1.5 -> -1 (floor would give -2), 0.99 -> 0 (background), 2.5 -> 2, -0.5 -> 0 (floor: -1), 1.0 -> 1.
  // Background pixels separate the three non-zero pixels, so each is its own region.
  const FeatureMaps m = OneMap({{-1.5f, 0.99f, 2.5f, -0.5f, 1.0f}});
  const std::vector<Region> g = ByPosition(FindAllRegions(m, 1.0f));
  ASSERT_EQ(g.size(), 3u);
  EXPECT_EQ(g[0].first_pixel, 0);
  EXPECT_EQ(g[0].level, -1);
  EXPECT_DOUBLE_EQ(g[0].energy, -1.5);
  EXPECT_EQ(g[1].first_pixel, 2);
  EXPECT_EQ(g[1].level, 2);
  EXPECT_DOUBLE_EQ(g[1].energy, 2.5);
  EXPECT_EQ(g[2].first_pixel, 4);
  EXPECT_EQ(g[2].level, 1);
  EXPECT_DOUBLE_EQ(g[2].energy, 1.0);
  for (const Region& r : g) EXPECT_EQ(r.pixels, 1);
}

TEST(RegionDetector, AllBackgroundGivesNoRegion) {
  // |a| < q everywhere: every level is trunc(a) = 0.
  const FeatureMaps m = OneMap({{0.99f, -0.99f}, {0.f, 0.5f}});
  EXPECT_TRUE(FindAllRegions(m, 1.0f).empty());
  EXPECT_TRUE(DetectRegions(m, RegionOptions{}).empty());
  EXPECT_TRUE(RegionalFeatures(m, {}).empty());
}

TEST(RegionDetector, HalfStepLevels) {
  // q = 0.5: 0.4/0.5 = 0.8 -> 0; 0.6/0.5 = 1.2 -> 1; 0.9/0.5 = 1.8 -> 1; 1.1/0.5 = 2.2 -> 2; -0.6/0.5 = -1.2 -> -1.
  // Regions: {0.6, 0.9} level 1, energy (0.6 + 0.9) / 2 = 0.75; {1.1} level 2; {-0.6} level -1.
  const FeatureMaps m = OneMap({{0.4f, 0.6f, 0.9f, 1.1f, -0.6f}});
  const std::vector<Region> g = ByPosition(FindAllRegions(m, 0.5f));
  ASSERT_EQ(g.size(), 3u);
  EXPECT_EQ(g[0].level, 1);
  EXPECT_EQ(g[0].pixels, 2);
  EXPECT_NEAR(g[0].energy, 0.75, 1e-7);
  ExpectBox(g[0], 0, 1, 1, 3);
  EXPECT_EQ(g[1].level, 2);
  EXPECT_NEAR(g[1].energy, 1.1, 1e-7);
  EXPECT_EQ(g[2].level, -1);
  EXPECT_NEAR(g[2].energy, -0.6, 1e-7);
  // With q = 1 the same row has levels 0 0 0 1 0: one region.
  EXPECT_EQ(FindAllRegions(m, 1.0f).size(), 1u);
}

// The 4 x 4, K = 2 example used by several tests below. Map 0:
//   2.2 1.5 0   0        levels  2 1 0 0
//   0   2.6 0   3.1              0 2 0 3
//   0   0   0   3.3              0 0 0 3
//   2.9 0   3.5 0                2 0 3 0
// Map 1 is below 1 everywhere (no region) and only adds a second descriptor dimension.
//   A: level 2 {(0,0),(1,1)} (diagonal neighbours join), first pixel 0, energy (2.2+2.6)/2 = 2.4, box [0,2)x[0,2)
//   B: level 1 {(0,1)} (touches A but another level), first pixel 1, energy 1.5, box [0,1)x[1,2)
//   C: level 3 {(1,3),(2,3),(3,2)}, first pixel 7, energy (3.1+3.3+3.5)/3 = 3.3, box [1,4)x[2,4)
//   D: level 2 {(3,0)} (same level as A, not connected to it), first pixel 12, energy 2.9, box [3,4)x[0,1)
FeatureMaps Example() {
  const float map0[4][4] = {{2.2f, 1.5f, 0, 0}, {0, 2.6f, 0, 3.1f}, {0, 0, 0, 3.3f}, {2.9f, 0, 3.5f, 0}};
  const float map1[4][4] = {{.1f, .2f, .3f, .4f}, {.5f, .6f, .7f, .8f}, {.9f, .1f, .2f, .3f}, {.4f, .5f, .6f, .7f}};
  FeatureMaps m(2, 4, 4);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      m.at(0, r, c) = map0[r][c];
      m.at(1, r, c) = map1[r][c];
    }
  return m;
}

TEST(RegionDetector, EightConnectedEqualLevelComponents) {
  const std::vector<Region> g = ByPosition(FindAllRegions(Example(), 1.0f));
  ASSERT_EQ(g.size(), 4u);
  const Region &A = g[0], &B = g[1], &C = g[2], &D = g[3];
  EXPECT_EQ(A.first_pixel, 0);
  EXPECT_EQ(A.level, 2);
  EXPECT_EQ(A.pixels, 2);
  EXPECT_NEAR(A.energy, 2.4, 1e-6);
  ExpectBox(A, 0, 2, 0, 2);
  EXPECT_EQ(B.first_pixel, 1);
  EXPECT_EQ(B.level, 1);
  EXPECT_EQ(B.pixels, 1);
  EXPECT_NEAR(B.energy, 1.5, 1e-6);
  ExpectBox(B, 0, 1, 1, 2);
  EXPECT_EQ(C.first_pixel, 7);
  EXPECT_EQ(C.level, 3);
  EXPECT_EQ(C.pixels, 3);
  EXPECT_NEAR(C.energy, 3.3, 1e-6);  // the mean of the activations, not of the levels (3)
  ExpectBox(C, 1, 4, 2, 4);
  EXPECT_EQ(D.first_pixel, 12);
  EXPECT_EQ(D.level, 2);
  EXPECT_EQ(D.pixels, 1);
  EXPECT_NEAR(D.energy, 2.9, 1e-6);
  ExpectBox(D, 3, 4, 0, 1);
  for (const Region& r : g) EXPECT_EQ(r.map, 0);
}

TEST(RegionDetector, TopRegionsByEnergyDescending) {
  // Energies: C 3.3 > D 2.9 > A 2.4 > B 1.5.
  const std::vector<Region> all = DetectRegions(Example(), RegionOptions{10, 1.0f});
  ASSERT_EQ(all.size(), 4u);  // fewer than N: all of them
  EXPECT_EQ(all[0].first_pixel, 7);
  EXPECT_EQ(all[1].first_pixel, 12);
  EXPECT_EQ(all[2].first_pixel, 0);
  EXPECT_EQ(all[3].first_pixel, 1);
  const std::vector<Region> top2 = DetectRegions(Example(), RegionOptions{2, 1.0f});
  ASSERT_EQ(top2.size(), 2u);
  EXPECT_EQ(top2[0].first_pixel, 7);
  EXPECT_EQ(top2[1].first_pixel, 12);
}

TEST(RegionDetector, RegionalFeatureIsBoxSumOfLocalDescriptors) {
  // Sums of (map0, map1) over each box; A's box also holds B's pixel 1.5 and the zero at (1,0).
  //   C [1,4)x[2,4): map0 0+3.1+0+3.3+3.5+0 = 9.9;  map1 .7+.8+.2+.3+.6+.7 = 3.3
  //   D [3,4)x[0,1): map0 2.9;                       map1 .4
  //   A [0,2)x[0,2): map0 2.2+1.5+0+2.6 = 6.3;       map1 .1+.2+.5+.6 = 1.4
  //   B [0,1)x[1,2): map0 1.5;                       map1 .2
  const FeatureMaps m = Example();
  const std::vector<Region> g = DetectRegions(m, RegionOptions{10, 1.0f});
  const std::vector<float> f = RegionalFeatures(m, g);
  const float expected[4][2] = {{9.9f, 3.3f}, {2.9f, 0.4f}, {6.3f, 1.4f}, {1.5f, 0.2f}};
  ASSERT_EQ(f.size(), 8u);
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 2; ++k) EXPECT_NEAR(f[i * 2 + k], expected[i][k], 1e-5) << "region " << i << " dim " << k;
}

TEST(RegionDetector, TiesGoToLowerMapThenEarlierFirstPixel) {
  // 3 x 3, K = 2, all other pixels 0. Map 0: 5 at (0,0) and at (2,2): same level, not connected -> two regions,
  // first pixels 0 and 8. Map 1: 5 at (1,1), first pixel 4. All three have energy 5.
  // Order: (map 0, px 0), (map 0, px 8), (map 1, px 4): the map index decides before the pixel.
  FeatureMaps m(2, 3, 3);
  m.at(0, 0, 0) = 5.f;
  m.at(0, 2, 2) = 5.f;
  m.at(1, 1, 1) = 5.f;
  const std::vector<Region> g = DetectRegions(m, RegionOptions{3, 1.0f});
  ASSERT_EQ(g.size(), 3u);
  EXPECT_EQ(std::make_pair(g[0].map, g[0].first_pixel), std::make_pair(0, 0));
  EXPECT_EQ(std::make_pair(g[1].map, g[1].first_pixel), std::make_pair(0, 8));
  EXPECT_EQ(std::make_pair(g[2].map, g[2].first_pixel), std::make_pair(1, 4));
  const std::vector<Region> top2 = DetectRegions(m, RegionOptions{2, 1.0f});
  ASSERT_EQ(top2.size(), 2u);
  EXPECT_EQ(top2[1].map, 0);
  EXPECT_EQ(top2[1].first_pixel, 8);
}

TEST(RegionDetector, SelectTopRegionsOrdersAnyInput) {
  // Hand-made regions in scrambled order; the expected order by (energy desc, map asc, first pixel asc):
  // id:      0    1    2    3    4    5    6
  // energy:  1    3    3    3    2    -1   3
  // map:     0    1    0    0    0    0    1
  // pixel:   0    0    9    2    5    0    1
  // -> 3 (3,m0,p2), 2 (3,m0,p9), 1 (3,m1,p0), 6 (3,m1,p1), 4 (2), 0 (1), 5 (-1)
  const double energy[] = {1, 3, 3, 3, 2, -1, 3};
  const int map[] = {0, 1, 0, 0, 0, 0, 1};
  const int pixel[] = {0, 0, 9, 2, 5, 0, 1};
  std::vector<Region> in;
  for (int i = 0; i < 7; ++i) {
    Region r;
    r.energy = energy[i];
    r.map = map[i];
    r.first_pixel = pixel[i];
    r.pixels = 10 + i;  // identifies the region
    in.push_back(r);
  }
  const std::vector<int> expected = {3, 2, 1, 6, 4, 0, 5};
  for (int n = 1; n <= 8; ++n) {
    const std::vector<Region> out = SelectTopRegions(in, n);
    ASSERT_EQ(out.size(), static_cast<size_t>(std::min(n, 7)));
    for (size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i].pixels - 10, expected[i]) << "N=" << n << " rank " << i;
  }
}

TEST(RegionDetector, LevelsBeyondIntRangeAreNotMerged) {
  // trunc(3e9 / 1) = 3e9 and trunc(-3e9 / 1) = -3e9 are different levels, so the two adjacent pixels are two
  // regions. Both quotients exceed the int range; converting them to int is undefined behaviour, and on x86
  // both became INT_MIN and were merged into one region. Acceptable: two regions with opposite-sign levels, or
  // a vpr::Error saying q is too small for these activations.
  const FeatureMaps m = OneMap({{3e9f, -3e9f}});
  try {
    const std::vector<Region> g = ByPosition(FindAllRegions(m, 1.0f));
    ASSERT_EQ(g.size(), 2u);
    EXPECT_GT(g[0].level, 0);
    EXPECT_LT(g[1].level, 0);
  } catch (const Error&) {
  }
  // The same through a tiny step: 1 / 1e-30 and 2 / 1e-30 are distinct (positive) levels.
  const FeatureMaps small = OneMap({{1.f, 2.f}});
  try {
    const std::vector<Region> g = FindAllRegions(small, 1e-30f);
    EXPECT_EQ(g.size(), 2u);
    for (const Region& r : g) EXPECT_GT(r.level, 0);
  } catch (const Error&) {
  }
}

TEST(RegionDetector, RejectsBadInput) {
  EXPECT_VPR_ERROR(FindAllRegions(FeatureMaps(), 1.0f), "empty");
  EXPECT_VPR_ERROR(FindAllRegions(FeatureMaps(0, 3, 3), 1.0f), "empty");
  EXPECT_VPR_ERROR(FindAllRegions(FeatureMaps(2, 0, 3), 1.0f), "empty");
  const FeatureMaps m = Example();
  EXPECT_VPR_ERROR(FindAllRegions(m, 0.f), "q");
  EXPECT_VPR_ERROR(FindAllRegions(m, -1.f), "q");
  EXPECT_VPR_ERROR(FindAllRegions(m, std::numeric_limits<float>::quiet_NaN()), "q");
  EXPECT_VPR_ERROR(DetectRegions(m, RegionOptions{200, 0.f}), "q");
  EXPECT_VPR_ERROR(DetectRegions(m, RegionOptions{200, -0.5f}), "q");
  EXPECT_VPR_ERROR(DetectRegions(m, RegionOptions{0, 1.f}), "N");
  EXPECT_VPR_ERROR(SelectTopRegions({}, -1), "N");
  EXPECT_VPR_ERROR((RegionOptions{200, 0.f}.Check()), "q");
  FeatureMaps nan = m;
  nan.at(1, 2, 3) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_VPR_ERROR(FindAllRegions(nan, 1.f), "non-finite");
  FeatureMaps short_data = m;
  short_data.data.pop_back();
  EXPECT_VPR_ERROR(FindAllRegions(short_data, 1.f), "expected K*H*W");
  Region outside;
  outside.r0 = 0, outside.r1 = 5, outside.c0 = 0, outside.c1 = 1;  // 5 rows in a 4-row map
  EXPECT_VPR_ERROR(RegionalFeatures(m, {outside}), "outside");
}

TEST(RegionDetector, FirstBadActivationIsNamed) {
  // Map 1 of the 4 x 4 example holds +inf at (2,1) = pixel 9 and map 0 a NaN at (3,3) = pixel 15: the
  // maps are checked in order, so map 0's NaN is named, through either entry point.
  FeatureMaps m = Example();
  m.at(1, 2, 1) = std::numeric_limits<float>::infinity();
  m.at(0, 3, 3) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_VPR_ERROR(DetectRegions(m, RegionOptions{2, 1.f}), "non-finite activation in map 0 at pixel 15");
  EXPECT_VPR_ERROR(FindAllRegions(m, 1.f), "non-finite activation in map 0 at pixel 15");
  m.at(0, 3, 3) = 0.5f;
  EXPECT_VPR_ERROR(DetectRegions(m, RegionOptions{2, 1.f}), "non-finite activation in map 1 at pixel 9");
  m.at(1, 2, 1) = -std::numeric_limits<float>::infinity();
  EXPECT_VPR_ERROR(DetectRegions(m, RegionOptions{2, 1.f}), "non-finite activation in map 1 at pixel 9");
  // Within a map, pixel order: an activation beyond the level range at pixel 2 comes before the -inf.
  m.at(1, 0, 2) = 4e9f;
  EXPECT_VPR_ERROR(DetectRegions(m, RegionOptions{2, 1.f}), "activation 4e+09", "exceeds the level range");
  // A finite activation whose level overflows only through a tiny q.
  const FeatureMaps one = OneMap({{0.f, 3.f}});
  EXPECT_VPR_ERROR(DetectRegions(one, RegionOptions{5, 1e-9f}), "exceeds the level range", "larger quantisation step");
}

TEST(RegionDetector, EmptyAndInconsistentMapsAreRefused) {
  EXPECT_VPR_ERROR(DetectRegions(FeatureMaps(), RegionOptions{}), "empty feature maps (0x0x0)");
  EXPECT_VPR_ERROR(DetectRegions(FeatureMaps(4, 3, 0), RegionOptions{}), "empty feature maps (4x3x0)");
  FeatureMaps short_data = Example();
  short_data.data.resize(5);
  EXPECT_VPR_ERROR(DetectRegions(short_data, RegionOptions{}), "holds 5 values, expected K*H*W");
  Region box;
  box.r0 = 0, box.r1 = 1, box.c0 = 0, box.c1 = 1;
  EXPECT_VPR_ERROR(RegionalFeatures(short_data, {box}), "holds 5 values");
  // No regions asked for: nothing to check, nothing returned.
  EXPECT_TRUE(RegionalFeatures(FeatureMaps(), {}).empty());
}

}  // namespace
}  // namespace vpr
