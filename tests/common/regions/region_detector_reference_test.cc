// DetectRegions and RegionalFeatures (common/regions/region_detector.h) against the slow reference of
// testing/region_reference.h: every region labelled by union-find, all of them sorted, boxes summed
// position by position. DetectRegions labels only the levels that can hold the top N, in passes from
// the top level down; the map families below make it take one pass, several, overshoot, or reach the
// negative levels, and the results must be those of the reference field for field.
#include <gtest/gtest.h>

#include <random>

#include "cnn/feature_network.h"
#include "cnn/model_spec.h"
#include "io/image_folder.h"
#include "regions/region_detector.h"
#include "testing/region_reference.h"
#include "testing/test_support.h"

namespace vpr {
namespace {

void ExpectSameRegions(const std::vector<Region>& got, const std::vector<Region>& want, const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (size_t i = 0; i < got.size(); ++i) EXPECT_TRUE(testing::SameRegion(got[i], want[i])) << what << ", rank " << i;
}

// Checks FindAllRegions against the reference (same regions in (map, first pixel) order, energies bit
// for bit: a region's activations sum exactly in double whatever the order, region_labelling.h), then
// DetectRegions for several N, also against SelectTopRegions(FindAllRegions), and their box sums.
void ExpectTopRegionsAsReference(const FeatureMaps& m, float q, const std::string& what) {
  const std::vector<Region> every = testing::ReferenceRegions(m, q);
  ExpectSameRegions(FindAllRegions(m, q), every, what + ", all regions");
  for (int n : {1, 2, 3, 5, 17, 50, 400, 100000}) {
    const std::string label = what + ", N=" + std::to_string(n);
    const std::vector<Region> got = DetectRegions(m, RegionOptions{n, q});
    ExpectSameRegions(got, testing::ReferenceTop(every, n), label);
    ExpectSameRegions(SelectTopRegions(FindAllRegions(m, q), n), got, label + " (FindAllRegions + SelectTopRegions)");
    EXPECT_EQ(RegionalFeatures(m, got), testing::ReferenceBoxSums(m, got)) << label;
  }
}

TEST(RegionDetectorReference, MixedSignLevels) {
  // Levels -2..2 with fractional activations: regions of both signs, energies that need every bit.
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> lv(-2, 2);
  std::uniform_real_distribution<float> frac(0.01f, 0.99f);
  for (int trial = 0; trial < 8; ++trial) {
    FeatureMaps m(4, 7 + trial % 3, 8);
    for (float& a : m.data) {
      const int L = lv(rng);
      a = L == 0 ? frac(rng) - 0.5f : (L > 0 ? L + frac(rng) : L - frac(rng));
    }
    ExpectTopRegionsAsReference(m, 1.0f, "mixed trial " + std::to_string(trial));
  }
}

TEST(RegionDetectorReference, TiedEnergies) {
  // Every activation is L + 0.5 (exact in binary): all regions of a level have the same energy, so the
  // order inside a level, and where N cuts it, is decided by map, then first pixel.
  std::mt19937 rng(12);
  std::uniform_int_distribution<int> lv(-1, 4);
  for (int trial = 0; trial < 8; ++trial) {
    FeatureMaps m(5, 6, 6);
    for (float& a : m.data) {
      const int L = lv(rng);
      a = L == 0 ? 0.25f : static_cast<float>(L) + (L > 0 ? 0.5f : -0.5f);
    }
    ExpectTopRegionsAsReference(m, 1.0f, "ties trial " + std::to_string(trial));
  }
}

TEST(RegionDetectorReference, LargeBlobsNeedSeveralPasses) {
  // Each map is mostly one blob of a high level with a few single pixels above and below it: many pixels
  // at the top levels but few regions, so the first level tried holds fewer than N regions and the
  // detector must go down several times (once by more than one level).
  std::mt19937 rng(13);
  std::uniform_real_distribution<float> frac(0.1f, 0.9f);
  std::uniform_int_distribution<int> pick(0, 99);
  for (int trial = 0; trial < 6; ++trial) {
    FeatureMaps m(3, 9, 9);
    for (int k = 0; k < m.K; ++k)
      for (int r = 0; r < m.H; ++r)
        for (int c = 0; c < m.W; ++c) {
          const int x = pick(rng);
          const int L = x < 70 ? 8 + k : (x < 80 ? 12 : (x < 90 ? 3 + x % 4 : 0));
          m.at(k, r, c) = L + frac(rng);
        }
    ExpectTopRegionsAsReference(m, 1.0f, "blobs trial " + std::to_string(trial));
  }
}

TEST(RegionDetectorReference, ThousandsOfLevels) {
  // q = 0.01 on activations up to 60: levels up to 6000, so the starting level comes from a long
  // binary search and the descent takes growing steps.
  std::mt19937 rng(14);
  std::uniform_real_distribution<float> act(0.f, 60.f);
  for (int trial = 0; trial < 5; ++trial) {
    FeatureMaps m(3, 8, 8);
    for (float& a : m.data) a = act(rng);
    ExpectTopRegionsAsReference(m, 0.01f, "wide trial " + std::to_string(trial));
  }
}

TEST(RegionDetectorReference, OnlyNegativeLevels) {
  // No positive level at all: every region is found by the final pass over the negative levels.
  std::mt19937 rng(15);
  std::uniform_real_distribution<float> act(-4.f, 0.5f);
  for (int trial = 0; trial < 5; ++trial) {
    FeatureMaps m(2, 7, 7);
    for (float& a : m.data) a = act(rng);
    ExpectTopRegionsAsReference(m, 1.0f, "negative trial " + std::to_string(trial));
  }
}

TEST(RegionDetectorReference, DescentByHand) {
  // One map, q = 1:
  //   5.5 5.5 0 4.2 0 3.7      A: level 5, 4 px, first pixel 0, energy 5.5, box [0,2)x[0,2)
  //   5.5 5.5 0 4.2 0 0        B: level 4, 3 px, first pixel 3, energy 4.2, box [0,3)x[3,4)
  //   0   0   0 4.2 0 2.9      C: level 3, first pixel 5, energy 3.7;  D: level 2, first pixel 17, energy 2.9
  // N = 3: 4 pixels reach level 5, so the detector starts there (A), goes to 4 (B), then two levels
  // down to 2 (C, D) and keeps A, B, C. Expected from the energies alone: A, B, C.
  FeatureMaps m(1, 3, 6);
  const float rows[3][6] = {{5.5f, 5.5f, 0, 4.2f, 0, 3.7f}, {5.5f, 5.5f, 0, 4.2f, 0, 0}, {0, 0, 0, 4.2f, 0, 2.9f}};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 6; ++c) m.at(0, r, c) = rows[r][c];
  const std::vector<Region> g = DetectRegions(m, RegionOptions{3, 1.0f});
  ASSERT_EQ(g.size(), 3u);
  EXPECT_EQ(std::make_tuple(g[0].level, g[0].pixels, g[0].first_pixel, g[0].r0, g[0].r1, g[0].c0, g[0].c1),
            std::make_tuple(5, 4, 0, 0, 2, 0, 2));
  EXPECT_EQ(std::make_tuple(g[1].level, g[1].pixels, g[1].first_pixel, g[1].r0, g[1].r1, g[1].c0, g[1].c1),
            std::make_tuple(4, 3, 3, 0, 3, 3, 4));
  EXPECT_EQ(std::make_tuple(g[2].level, g[2].pixels, g[2].first_pixel, g[2].r0, g[2].r1, g[2].c0, g[2].c1),
            std::make_tuple(3, 1, 5, 0, 1, 5, 6));
  EXPECT_DOUBLE_EQ(g[0].energy, 5.5);
  EXPECT_NEAR(g[1].energy, 4.2, 1e-6);
  EXPECT_NEAR(g[2].energy, 3.7, 1e-6);
  const std::vector<Region> all4 = DetectRegions(m, RegionOptions{4, 1.0f});
  ASSERT_EQ(all4.size(), 4u);
  EXPECT_EQ(all4[3].first_pixel, 17);
  EXPECT_EQ(all4[3].level, 2);
}

TEST(RegionDetectorReference, BoxSumsOfArbitraryBoxes) {
  // Any box, not only regions' own: the direct sums of every position, rounded once.
  std::mt19937 rng(16);
  std::uniform_real_distribution<float> act(-3.f, 30.f);
  FeatureMaps m(6, 9, 11);
  for (float& a : m.data) a = act(rng);
  std::vector<Region> boxes;
  for (int r0 = 0; r0 < m.H; r0 += 2)
    for (int c0 = 0; c0 < m.W; c0 += 3) {
      Region g;
      g.r0 = r0, g.c0 = c0, g.r1 = std::min(m.H, r0 + 1 + (r0 + c0) % 5), g.c1 = std::min(m.W, c0 + 1 + c0 % 4);
      boxes.push_back(g);
    }
  EXPECT_EQ(RegionalFeatures(m, boxes), testing::ReferenceBoxSums(m, boxes));
}

TEST(RegionDetectorReferenceSharedData, GardensPointFire7MapsAtTheShippedDefault) {
  if (!testing::HaveSqueezeNetAndGardensPoint()) GTEST_SKIP() << testing::NoSqueezeNetOrGardensPoint();
  FeatureNetwork net(FindModelSpec("squeezenet1.1_places365"), "fire7/concat");
  const std::string dir = testing::SharedDataDir() + "/datasets/gardens_point_walking/";
  for (const std::string image : {"day_left/Image000.jpg", "night_right/Image120.jpg"}) {
    const FeatureMaps m = net.Compute(ReadImage(dir + image));
    const std::vector<Region> want = testing::ReferenceTop(testing::ReferenceRegions(m, 1.0f), 400);
    const std::vector<Region> got = DetectRegions(m, RegionOptions{});
    ExpectSameRegions(got, want, image);
    EXPECT_EQ(RegionalFeatures(m, got), testing::ReferenceBoxSums(m, want)) << image;
  }
}

}  // namespace
}  // namespace vpr
