// VLAD encoding (common/vlad/vlad_encoder.h) on a vocabulary small enough to do by hand: hard assignment with
// exact ties, residual sums, signed square root, global and intra normalisation, sparse storage, the
// all-zero case.
#include "vlad/vlad_encoder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "cnn/feature_network.h"
#include "cnn/model_spec.h"
#include "io/image_folder.h"
#include "regions/region_detector.h"
#include "testing/test_support.h"
#include "testing/vlad_reference.h"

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
  // use that as an index (it did: sums[-K] is written, corrupting the heap). Expected: vpr::Error naming
  // the first such feature.
  const float nan_row[] = {1, 2, std::numeric_limits<float>::quiet_NaN(), 0};
  EXPECT_VPR_ERROR(EncodeVlad(ThreeWords(), nan_row, 2, Options(VladNormalization::kGlobal)),
                   "regional feature 1 holds a non-finite value");
  const float inf_row[] = {std::numeric_limits<float>::infinity(), 0};
  EXPECT_VPR_ERROR(EncodeVlad(ThreeWords(), inf_row, 1, Options(VladNormalization::kGlobal)),
                   "regional feature 0 holds a non-finite value");
  const float both[] = {1, 1, 2, -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN(), 0};
  EXPECT_VPR_ERROR(EncodeVlad(ThreeWords(), both, 3, Options(VladNormalization::kIntra)), "regional feature 1 holds");
}

TEST(VladEncoder, AgreesWithReferenceOnRandomFeatures) {
  // Features near random words (non-negative, as box sums of ReLU maps are), a quarter of them repeated
  // (regions sharing a box), more than one product block; every power and normalisation.
  std::mt19937 rng(31);
  const int V = 40, K = 52, n = 230;
  std::uniform_real_distribution<float> act(0.f, 20.f), jitter(-2.f, 2.f);
  std::uniform_int_distribution<int> word(0, V - 1), earlier(0, 59);
  std::vector<float> c(V * K), f(n * K);
  for (float& x : c) x = act(rng);
  const Vocabulary vocab({"test", "blob", n, 1.0f}, V, K, c);
  for (int i = 0; i < n; ++i) {
    if (i >= 60 && i % 4 == 0) {
      std::copy_n(&f[earlier(rng) * K], K, &f[i * K]);
      continue;
    }
    const int u = word(rng);
    for (int k = 0; k < K; ++k) f[i * K + k] = std::max(0.f, c[u * K + k] + jitter(rng));
  }
  for (VladNormalization norm : {VladNormalization::kGlobal, VladNormalization::kIntra})
    for (float power : {0.5f, 1.0f, 0.25f})
      for (int count : {1, 7, n}) {
        const VladDescriptor d = EncodeVlad(vocab, f.data(), count, Options(norm, power));
        EXPECT_TRUE(testing::WithinFloatRounding(d, testing::ReferenceVlad(vocab, f.data(), count, Options(norm, power))))
            << ToString(norm) << " power " << power << " n " << count;
      }
}

TEST(VladEncoderSharedData, GardensPointFeaturesAtTheShippedDefault) {
  // Real regional features (fire7, N = 400) of a day_left frame against 256 words taken from the distinct
  // features of two night_right frames: the features lie close to their words, as with a trained
  // vocabulary, so the float screen leaves several candidates per row.
  if (!testing::HaveSqueezeNetAndGardensPoint()) GTEST_SKIP() << testing::NoSqueezeNetOrGardensPoint();
  const ModelSpec spec = FindModelSpec("squeezenet1.1_places365");
  FeatureNetwork net(spec, "fire7/concat");
  const std::string dir = testing::SharedDataDir() + "/datasets/gardens_point_walking/";
  auto features_of = [&](const std::string& image) {
    const FeatureMaps m = net.Compute(ReadImage(dir + image));
    return RegionalFeatures(m, DetectRegions(m, RegionOptions{}));
  };
  const int K = 384, V = 256;
  std::vector<float> words;
  for (const std::string image : {"night_right/Image050.jpg", "night_right/Image150.jpg"}) {
    const std::vector<float> f = features_of(image);
    for (size_t i = 0; i < f.size() / K && words.size() < static_cast<size_t>(V) * K; ++i) {
      bool seen = false;
      for (size_t j = 0; j < words.size() / K && !seen; ++j) seen = std::equal(&f[i * K], &f[(i + 1) * K], &words[j * K]);
      if (!seen) words.insert(words.end(), &f[i * K], &f[(i + 1) * K]);
    }
  }
  ASSERT_EQ(words.size(), static_cast<size_t>(V) * K);
  const Vocabulary vocab({spec.name, "fire7/concat", 400, 1.0f}, V, K, words);
  const std::vector<float> f = features_of("day_left/Image060.jpg");
  const int n = static_cast<int>(f.size() / K);
  ASSERT_EQ(n, 400);
  EXPECT_EQ(vocab.Assign(f.data(), n), testing::BruteNearest(vocab, f.data(), n));
  EXPECT_TRUE(testing::WithinFloatRounding(EncodeVlad(vocab, f.data(), n, VladOptions{}),
                                           testing::ReferenceVlad(vocab, f.data(), n, VladOptions{})));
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
