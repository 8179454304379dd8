// Region codes and signatures (common/rerank/region_code.h). The codes are signs of a pseudo-random
// projection, so their bits are not computed by hand; what is checked is what the code promises:
// invariance to scale (Hellinger), the sign-random-projection law (a fraction theta / pi of the bits
// differ for Hellinger vectors at angle theta, Charikar 2002), distinct boxes once in energy order.
#include "rerank/region_code.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "testing/test_support.h"

namespace vpr {
namespace {

constexpr int K = 384;

// 1 on dims [first, last), 0 elsewhere (times `scale`).
std::vector<float> Block(int first, int last, float scale = 1.f) {
  std::vector<float> f(K, 0.f);
  for (int k = first; k < last; ++k) f[k] = scale;
  return f;
}

std::vector<uint8_t> Code(const RegionCoder& coder, const std::vector<float>& f) {
  std::vector<uint8_t> c(kRegionCodeBytes);
  coder.EncodeOne(f.data(), c.data());
  return c;
}

Region Box(int r0, int r1, int c0, int c1) {
  Region g;
  g.r0 = r0, g.r1 = r1, g.c0 = c0, g.c1 = c1;
  return g;
}

TEST(RegionCode, CodeDistanceCountsDifferingBits) {
  std::vector<uint8_t> a(kRegionCodeBytes, 0), b(kRegionCodeBytes, 0);
  EXPECT_EQ(CodeDistance(a.data(), b.data()), 0);
  b[0] = 0xFF;                     // 8 bits
  b[kRegionCodeBytes - 1] = 0x81;  // 2 more
  b[20] = 0x10;                    // 1 more
  EXPECT_EQ(CodeDistance(a.data(), b.data()), 11);
  EXPECT_EQ(CodeDistance(b.data(), a.data()), 11);
  std::fill(a.begin(), a.end(), 0xFF);
  EXPECT_EQ(CodeDistance(a.data(), std::vector<uint8_t>(kRegionCodeBytes, 0).data()), kRegionCodeBits);
}

TEST(RegionCode, HellingerMakesTheCodeScaleInvariant) {
  const RegionCoder coder(K);
  const std::vector<float> f = Block(10, 200);
  EXPECT_EQ(Code(coder, f), Code(coder, Block(10, 200, 37.5f)));
  // Negative activations count as 0 (features are sums of ReLU outputs).
  std::vector<float> g = f;
  g[300] = -4.f;
  EXPECT_EQ(Code(coder, f), Code(coder, g));
  // No energy at all: every projection is 0, every bit set.
  EXPECT_EQ(Code(coder, std::vector<float>(K, 0.f)), std::vector<uint8_t>(kRegionCodeBytes, 0xFF));
}

TEST(RegionCode, DifferingBitsFollowTheAngle) {
  const RegionCoder coder(K);
  // Hellinger vectors of Block(a, b) are 1/sqrt(b - a) on [a, b): the cosine of two is their
  // overlap over sqrt of the lengths' product. Expected differing bits 512 * theta / pi, standard
  // deviation sqrt(512 p (1 - p)) <= 11.3; allowed: 4 of them.
  struct Case {
    std::vector<float> a, b;
    double cosine;
  };
  const Case cases[] = {
      {Block(0, 192), Block(96, 288), 0.5},                  // 60 degrees: 170.7 bits
      {Block(0, 192), Block(192, 384), 0.0},                 // 90 degrees: 256 bits
      {Block(0, 100), Block(0, 400 - 16), 100.0 / std::sqrt(100.0 * 384)},  // 59.3 degrees
      {Block(0, 300), Block(30, 330), 270.0 / 300},          // 25.8 degrees: 73.4 bits
  };
  for (const Case& c : cases) {
    const double expected = kRegionCodeBits * std::acos(c.cosine) / M_PI;
    const std::vector<uint8_t> x = Code(coder, c.a), y = Code(coder, c.b);
    EXPECT_NEAR(CodeDistance(x.data(), y.data()), expected, 45.0) << "cosine " << c.cosine;
  }
}

TEST(RegionCode, SignatureKeepsEachBoxOnceInEnergyOrder) {
  const RegionCoder coder(K);
  // Regions in energy order; the third repeats the first's box (another map, same box: same feature).
  const std::vector<Region> regions = {Box(0, 2, 0, 3), Box(5, 6, 1, 2), Box(0, 2, 0, 3), Box(7, 13, 0, 13)};
  std::vector<float> features;
  for (const auto& f : {Block(0, 50), Block(50, 100), Block(0, 50), Block(100, 384)})
    features.insert(features.end(), f.begin(), f.end());
  const RegionSignature s = coder.Encode(features.data(), regions);
  s.Validate();
  EXPECT_EQ(s.count, 3);
  EXPECT_EQ(s.code_bytes, kRegionCodeBytes);
  EXPECT_EQ(s.boxes, (std::vector<uint8_t>{0, 2, 0, 3, 5, 6, 1, 2, 7, 13, 0, 13}));
  std::vector<uint8_t> expected;
  for (const auto& f : {Block(0, 50), Block(50, 100), Block(100, 384)}) {
    const std::vector<uint8_t> c = Code(coder, f);
    expected.insert(expected.end(), c.begin(), c.end());
  }
  EXPECT_EQ(s.codes, expected);
  EXPECT_EQ(s.bytes(), 3u * (4 + kRegionCodeBytes));
  EXPECT_TRUE(coder.Encode(features.data(), {}).empty());
}

TEST(RegionCode, BoxesBeyondAByteGiveNoSignature) {
  const RegionCoder coder(K);
  const std::vector<float> f = Block(0, 10);
  EXPECT_EQ(coder.Encode(f.data(), {Box(0, 255, 0, 255)}).count, 1);
  EXPECT_TRUE(coder.Encode(f.data(), {Box(250, 256, 0, 1)}).empty());
}

TEST(RegionCode, RefusesBadInput) {
  EXPECT_VPR_ERROR(RegionCoder(0), "dimension", "0");
  const RegionCoder coder(K);
  std::vector<float> f = Block(0, 10);
  EXPECT_VPR_ERROR(coder.Encode(f.data(), {Box(2, 2, 0, 1)}), "region 0", "empty box");
  f[3] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_VPR_ERROR(coder.Encode(f.data(), {Box(0, 1, 0, 1)}), "non-finite", "dimension 3");
}

TEST(RegionCode, AnotherSeedIsAnotherCode) {
  const std::vector<float> f = Block(0, 192);
  const std::vector<uint8_t> a = Code(RegionCoder(K), f), b = Code(RegionCoder(K, 12345), f);
  // Independent projections: about half the bits differ.
  EXPECT_NEAR(CodeDistance(a.data(), b.data()), kRegionCodeBits / 2, 45);
  EXPECT_EQ(a, Code(RegionCoder(K, kRegionCodeSeed), f));
}

}  // namespace
}  // namespace vpr
