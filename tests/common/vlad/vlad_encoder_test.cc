// VLAD encoding (common/vlad/vlad_encoder.h) on a vocabulary small enough to do by hand: hard assignment with
// exact ties, residual sums, signed square root, global and intra normalisation, sparse storage, the
// all-zero case.
#include "vlad/vlad_encoder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "testing/test_support.h"

namespace vpr {
namespace {

// V = 3, K = 2: c0 = (0,0), c1 = (4,0), c2 = (0,4).
Vocabulary ThreeWords() { return Vocabulary({"test", "blob", 10, 1.0f}, 3, 2, {0, 0, 4, 0, 0, 4}); }

// Four features and their squared distances to c0, c1, c2:
//   f0 = ( 1, 2): 1+4=5,  9+4=13,  1+4=5   -> tie c0/c2 -> word 0, residual ( 1, 2)
//   f1 = (-2, 5): 4+25=29, 36+25=61, 4+1=5  -> word 2, residual (-2, 1)
//   f2 = (-1, 3): 1+9=10, 25+9=34,  1+1=2   -> word 2, residual (-1,-1)
//   f3 = ( 2,-1): 4+1=5,  4+1=5,    4+25=29 -> tie c0/c1 -> word 0, residual ( 2,-1)
// Sums: word 0 (3, 1), word 1 empty, word 2 (-3, 0).
const std::vector<float> kFeatures = {1, 2, -2, 5, -1, 3, 2, -1};

VladOptions Options(VladNormalization n, float power = 0.5f) {
  VladOptions o;
  o.normalization = n;
  o.power = power;
  return o;
}

void ExpectValues(const VladDescriptor& d, const std::vector<double>& expected) {
  ASSERT_EQ(d.values.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(d.values[i], expected[i], 1e-6) << "value " << i;
}

TEST(VladEncoder, GlobalNormalisationByHand) {
  // Signed square root: word 0 (sqrt3, 1), word 2 (-sqrt3, 0). ||.||^2 = 3 + 1 + 3 + 0 = 7.
  bool all_zero = true;
  const VladDescriptor d = EncodeVlad(ThreeWords(), kFeatures.data(), 4, Options(VladNormalization::kGlobal), &all_zero);
  EXPECT_FALSE(all_zero);
  EXPECT_EQ(d.V, 3);
  EXPECT_EQ(d.K, 2);
  EXPECT_EQ(d.words, (std::vector<WordId>{0, 2}));  // ties to the lower index put f0, f3 in word 0, not 2 and 1
  const double s7 = std::sqrt(7.0);
  ExpectValues(d, {std::sqrt(3.0) / s7, 1 / s7, -std::sqrt(3.0) / s7, 0});
  EXPECT_NO_THROW(d.Validate());
}

TEST(VladEncoder, IntraNormalisationByHand) {
  // Per word: (sqrt3, 1) / 2 and (-sqrt3, 0) / sqrt3 = (-1, 0); then ||.||^2 = 1 + 1 = 2, so / sqrt2.
  const VladDescriptor d = EncodeVlad(ThreeWords(), kFeatures.data(), 4, Options(VladNormalization::kIntra));
  EXPECT_EQ(d.words, (std::vector<WordId>{0, 2}));
  const double s2 = std::sqrt(2.0);
  ExpectValues(d, {std::sqrt(3.0) / (2 * s2), 1 / (2 * s2), -1 / s2, 0});
}

TEST(VladEncoder, PowerOneDisablesSignedRoot) {
  // Sums (3, 1), (-3, 0): ||.||^2 = 9 + 1 + 9 = 19.
  const VladDescriptor d = EncodeVlad(ThreeWords(), kFeatures.data(), 4, Options(VladNormalization::kGlobal, 1.0f));
  const double s19 = std::sqrt(19.0);
  ExpectValues(d, {3 / s19, 1 / s19, -3 / s19, 0});
}

TEST(VladEncoder, OtherPowerAppliesToMagnitudeAndKeepsSign) {
  // gamma = 0.25 on (3, 1, -3, 0): (3^.25, 1, -3^.25, 0); ||.||^2 = 2 sqrt3 + 1.
  const VladDescriptor d = EncodeVlad(ThreeWords(), kFeatures.data(), 4, Options(VladNormalization::kGlobal, 0.25f));
  const double r = std::pow(3.0, 0.25), n = std::sqrt(2 * std::sqrt(3.0) + 1);
  ExpectValues(d, {r / n, 1 / n, -r / n, 0});
}

TEST(VladEncoder, DenseFormHasZeroBlockForEmptyWord) {
  const VladDescriptor d = EncodeVlad(ThreeWords(), kFeatures.data(), 4, Options(VladNormalization::kGlobal));
  const std::vector<float> dense = d.ToDense();
  ASSERT_EQ(dense.size(), 6u);
  EXPECT_EQ(dense[2], 0.f);  // word 1
  EXPECT_EQ(dense[3], 0.f);
  EXPECT_EQ(dense[4], d.values[2]);  // word 2's block
  double n = 0;
  for (float v : dense) n += static_cast<double>(v) * v;
  EXPECT_NEAR(n, 1.0, 1e-6);
}

TEST(VladEncoder, SingleFeatureUsesOnlyItsWord) {
  // f = (5, 1) -> c1 (distance 1+1 = 2; c0: 26, c2: 34), residual (1, 1) -> sqrt -> (1,1)/sqrt2.
  const float f[] = {5, 1};
  const VladDescriptor d = EncodeVlad(ThreeWords(), f, 1, Options(VladNormalization::kIntra));
  EXPECT_EQ(d.words, (std::vector<WordId>{1}));
  ExpectValues(d, {1 / std::sqrt(2.0), 1 / std::sqrt(2.0)});
}

TEST(VladEncoder, ZeroResidualsStayZeroWithoutNaN) {
  // Zero features with a zero centroid (c0): every residual is 0 -> one word with values (0, 0), no NaN.
  const std::vector<float> zeros(10, 0.f);
  for (VladNormalization n : {VladNormalization::kGlobal, VladNormalization::kIntra}) {
    bool all_zero = false;
    const VladDescriptor d = EncodeVlad(ThreeWords(), zeros.data(), 5, Options(n), &all_zero);
    EXPECT_TRUE(all_zero) << ToString(n);
    EXPECT_EQ(d.words, (std::vector<WordId>{0}));
    ExpectValues(d, {0, 0});
    for (float v : d.values) EXPECT_FALSE(std::isnan(v));
    EXPECT_NO_THROW(d.Validate());
  }
}

TEST(VladEncoder, CancellingResidualsReportAllZero) {
  // (1,0) and (-1,0) both go to c0; residuals cancel to (0, 0).
  const float f[] = {1, 0, -1, 0};
  bool all_zero = false;
  const VladDescriptor d = EncodeVlad(ThreeWords(), f, 2, Options(VladNormalization::kIntra), &all_zero);
  EXPECT_TRUE(all_zero);
  ExpectValues(d, {0, 0});
}

TEST(VladEncoder, NoRegionsGiveEmptyDescriptor) {
  bool all_zero = false;
  const VladDescriptor d = EncodeVlad(ThreeWords(), nullptr, 0, Options(VladNormalization::kGlobal), &all_zero);
  EXPECT_TRUE(d.empty());
  EXPECT_TRUE(d.values.empty());
  EXPECT_EQ(d.V, 3);
  EXPECT_EQ(d.K, 2);
  EXPECT_TRUE(all_zero);
  EXPECT_NO_THROW(d.Validate());
  EXPECT_EQ(Score(d, d), 0.f);
}

TEST(VladEncoder, Deterministic) {
  const VladDescriptor a = EncodeVlad(ThreeWords(), kFeatures.data(), 4, Options(VladNormalization::kIntra));
  const VladDescriptor b = EncodeVlad(ThreeWords(), kFeatures.data(), 4, Options(VladNormalization::kIntra));
  EXPECT_EQ(a.words, b.words);
  EXPECT_EQ(a.values, b.values);
}

TEST(VladEncoder, RejectsNonFiniteFeatures) {
  // A NaN or infinite feature has no nearest word: NearestWords returns -1 for it, and EncodeVlad must not
  // use that as an index (it did: sums[-K] is written, corrupting the heap). Expected: vpr::Error.
  const float nan_row[] = {1, 2, std::numeric_limits<float>::quiet_NaN(), 0};
  EXPECT_VPR_ERROR(EncodeVlad(ThreeWords(), nan_row, 2, Options(VladNormalization::kGlobal)), "");
  const float inf_row[] = {std::numeric_limits<float>::infinity(), 0};
  EXPECT_VPR_ERROR(EncodeVlad(ThreeWords(), inf_row, 1, Options(VladNormalization::kGlobal)), "");
}

TEST(VladEncoder, OptionsAndNames) {
  EXPECT_EQ(ParseNormalization("global"), VladNormalization::kGlobal);
  EXPECT_EQ(ParseNormalization("intra"), VladNormalization::kIntra);
  EXPECT_EQ(ToString(VladNormalization::kGlobal), "global");
  EXPECT_EQ(ToString(VladNormalization::kIntra), "intra");
  EXPECT_VPR_ERROR(ParseNormalization("Global"), "Global", "intra");
  EXPECT_VPR_ERROR(Options(VladNormalization::kGlobal, 0.f).Check(), "power");
  EXPECT_VPR_ERROR(Options(VladNormalization::kGlobal, 1.5f).Check(), "power");
  EXPECT_VPR_ERROR(EncodeVlad(ThreeWords(), kFeatures.data(), 4, Options(VladNormalization::kGlobal, -1.f)), "power");
  EXPECT_VPR_ERROR(EncodeVlad(ThreeWords(), kFeatures.data(), -1, Options(VladNormalization::kGlobal)), "negative");
}

}  // namespace
}  // namespace vpr
