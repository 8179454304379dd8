// From maps to a place descriptor (common/pipeline/place_encoder.h), and the whole chain without files:
// a tiny in-memory network on synthetic images -> regions -> k-means vocabulary -> VLAD -> scores.
#include "pipeline/place_encoder.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "cnn/feature_network.h"
#include "testing/test_support.h"
#include "vlad/kmeans.h"

namespace vpr {
namespace {

// 3 x 3, K = 2. Map 0 has a level-2 region {(0,0),(0,1)} (energy 2.5) and a level-1 region {(2,2)} (1.5);
// map 1 has a level-3 region {(1,1)} (3.2). Regions by energy: (1,1) map 1, then the map-0 pair, then (2,2).
FeatureMaps SmallMaps() {
  FeatureMaps m(2, 3, 3);
  m.at(0, 0, 0) = 2.4f;
  m.at(0, 0, 1) = 2.6f;
  m.at(0, 2, 2) = 1.5f;
  m.at(1, 1, 1) = 3.2f;
  m.at(1, 0, 0) = 0.5f;
  return m;
}

TEST(PlaceEncoder, RegionalFeaturesOfTopRegions) {
  // Top 2: box [1,2)x[1,2) sums (map0, map1) = (0, 3.2); box [0,1)x[0,2) sums (2.4+2.6, 0.5+0) = (5, 0.5).
  const RegionalFeatureSet f = ComputeRegionalFeatures(SmallMaps(), RegionOptions{2, 1.0f});
  EXPECT_EQ(f.n, 2);
  EXPECT_EQ(f.K, 2);
  ASSERT_EQ(f.data.size(), 4u);
  EXPECT_NEAR(f.data[0], 0.0, 1e-6);
  EXPECT_NEAR(f.data[1], 3.2, 1e-6);
  EXPECT_NEAR(f.data[2], 5.0, 1e-6);
  EXPECT_NEAR(f.data[3], 0.5, 1e-6);
}

TEST(PlaceEncoder, EncodeIsRegionsThenVlad) {
  // Words c0 = (0, 3), c1 = (5, 0): the two regional features above, (0, 3.2) -> c0 with residual (0, 0.2)
  // and (5, 0.5) -> c1 with residual (0, 0.5). Signed root: (0, sqrt .2), (0, sqrt .5); ||.||^2 = 0.7.
  const Vocabulary vocab({"tiny", "conv", 2, 1.0f}, 2, 2, {0, 3, 5, 0});
  const PlaceEncoder enc(vocab, RegionOptions{2, 1.0f}, VladOptions{});
  bool all_zero = true;
  const VladDescriptor d = enc.Encode(SmallMaps(), &all_zero);
  EXPECT_FALSE(all_zero);
  EXPECT_EQ(d.words, (std::vector<WordId>{0, 1}));
  ASSERT_EQ(d.values.size(), 4u);
  EXPECT_NEAR(d.values[0], 0, 1e-6);
  EXPECT_NEAR(d.values[1], std::sqrt(0.2 / 0.7), 1e-6);
  EXPECT_NEAR(d.values[2], 0, 1e-6);
  EXPECT_NEAR(d.values[3], std::sqrt(0.5 / 0.7), 1e-6);
  EXPECT_EQ(&enc.vocabulary(), &vocab);
  EXPECT_EQ(enc.region_options().top_n, 2);
}

TEST(PlaceEncoder, SignatureComesFromTheSameRegions) {
  // The signature of the descriptor's two regions, boxes [1,2)x[1,2) then [0,1)x[0,2) (energy order),
  // with the codes of their features (0, 3.2) and (5, 0.5).
  const Vocabulary vocab({"tiny", "conv", 2, 1.0f}, 2, 2, {0, 3, 5, 0});
  const PlaceEncoder enc(vocab, RegionOptions{2, 1.0f}, VladOptions{});
  const PlaceEncoding e = enc.EncodeWithSignature(SmallMaps());
  const VladDescriptor d = enc.Encode(SmallMaps());
  EXPECT_EQ(e.descriptor.words, d.words);
  EXPECT_EQ(e.descriptor.values, d.values);
  EXPECT_EQ(e.signature.count, 2);
  EXPECT_EQ(e.signature.boxes, (std::vector<uint8_t>{1, 2, 1, 2, 0, 1, 0, 2}));
  const RegionCoder coder(2);
  std::vector<uint8_t> a(kRegionCodeBytes), b(kRegionCodeBytes);
  const float fa[] = {0.f, 3.2f}, fb[] = {5.f, 0.5f};
  coder.EncodeOne(fa, a.data());
  coder.EncodeOne(fb, b.data());
  a.insert(a.end(), b.begin(), b.end());
  EXPECT_EQ(e.signature.codes, a);
  EXPECT_VPR_ERROR(PlaceEncoder(vocab, RegionOptions{2, 1.0f}, VladOptions{}).EncodeWithSignature(FeatureMaps(3, 3, 3)),
                   "K=3", "K=2");
}

TEST(PlaceEncoder, BackgroundImageGivesEmptyDescriptor) {
  const Vocabulary vocab({"tiny", "conv", 2, 1.0f}, 2, 2, {0, 3, 5, 0});
  const PlaceEncoder enc(vocab, RegionOptions{2, 1.0f}, VladOptions{});
  FeatureMaps zeros(2, 3, 3);
  bool all_zero = false;
  EXPECT_TRUE(enc.Encode(zeros, &all_zero).empty());
  EXPECT_TRUE(all_zero);
}

TEST(PlaceEncoder, RejectsMismatchAndBadOptions) {
  const Vocabulary vocab({"tiny", "conv", 2, 1.0f}, 2, 3, {0, 3, 5, 0, 1, 1});
  const PlaceEncoder enc(vocab, RegionOptions{2, 1.0f}, VladOptions{});
  EXPECT_VPR_ERROR(enc.Encode(SmallMaps()), "K=2", "K=3");
  EXPECT_VPR_ERROR(PlaceEncoder(vocab, RegionOptions{0, 1.0f}, VladOptions{}), "N");
  EXPECT_VPR_ERROR(PlaceEncoder(vocab, RegionOptions{2, 1.0f}, VladOptions{VladNormalization::kGlobal, 0.f}), "power");
}

// --- End to end, no files -------------------------------------------------------------------------------

// 1x1 convolution 3 -> 4 (B, G, R, R - B), ReLU, 2x2 max pooling: a 32 x 32 image gives 4 x 16 x 16 maps.
cv::dnn::Net TinyNet() {
  cv::dnn::Net net;
  cv::dnn::LayerParams conv;
  conv.name = "conv";
  conv.type = "Convolution";
  conv.set("kernel_size", 1);
  conv.set("num_output", 4);
  conv.set("bias_term", false);
  const int shape[] = {4, 3, 1, 1};
  cv::Mat w(4, shape, CV_32F);
  const float wv[] = {1, 0, 0, 0, 1, 0, 0, 0, 1, -1, 0, 1};
  std::copy(wv, wv + 12, w.ptr<float>());
  conv.blobs = {w};
  net.addLayerToPrev(conv.name, conv.type, conv);
  cv::dnn::LayerParams relu;
  relu.name = "relu";
  relu.type = "ReLU";
  net.addLayerToPrev(relu.name, relu.type, relu);
  cv::dnn::LayerParams pool;
  pool.name = "pool";
  pool.type = "Pooling";
  pool.set("pool", "max");
  pool.set("kernel_size", 2);
  pool.set("stride", 2);
  net.addLayerToPrev(pool.name, pool.type, pool);
  return net;
}

ModelSpec TinySpec() {
  ModelSpec s;
  s.name = "tiny";
  s.format = "caffe";
  s.input_width = 32;
  s.input_height = 32;
  s.scale = 1.0 / 64;  // activations in [0, 4): levels 0..3 with q = 1
  s.default_blob = "pool";
  s.nonnegative_blobs = {"pool"};
  s.source_file = "in memory";
  return s;
}

// A synthetic scene: a colour gradient in a random direction with five random rectangles and discs on it.
cv::Mat Scene(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> colour(0, 255), pos(0, 31), size(3, 10);
  const cv::Vec3d from(colour(rng), colour(rng), colour(rng)), to(colour(rng), colour(rng), colour(rng));
  const double angle = std::uniform_real_distribution<double>(0, 2 * M_PI)(rng);
  cv::Mat img(32, 32, CV_8UC3);
  for (int r = 0; r < 32; ++r)
    for (int c = 0; c < 32; ++c) {
      const double t = 0.5 + ((c - 15.5) * std::cos(angle) + (r - 15.5) * std::sin(angle)) / 45.0;
      const cv::Vec3d v = from * (1 - t) + to * t;
      img.at<cv::Vec3b>(r, c) = cv::Vec3b(cv::saturate_cast<uint8_t>(v[0]), cv::saturate_cast<uint8_t>(v[1]),
                                          cv::saturate_cast<uint8_t>(v[2]));
    }
  for (int i = 0; i < 5; ++i) {
    const cv::Scalar col(colour(rng), colour(rng), colour(rng));
    const cv::Point p(pos(rng), pos(rng));
    const int s = size(rng);
    if (i % 2)
      cv::circle(img, p, s, col, cv::FILLED);
    else
      cv::rectangle(img, p, p + cv::Point(s, s * 2 / 3), col, cv::FILLED);
  }
  return img;
}

// The same scene seen again: per-pixel noise of +-6 levels.
cv::Mat Revisit(const cv::Mat& img, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> noise(-6, 6);
  cv::Mat out = img.clone();
  for (auto it = out.begin<cv::Vec3b>(); it != out.end<cv::Vec3b>(); ++it)
    for (int ch = 0; ch < 3; ++ch) (*it)[ch] = cv::saturate_cast<uint8_t>((*it)[ch] + noise(rng));
  return out;
}

// Regional features of scenes 1000 .. 1000 + count - 1 (training scenes, none of them a test scene).
RegionalFeatureSet TrainingFeatures(FeatureNetwork& net, const RegionOptions& regions, int count) {
  RegionalFeatureSet all;
  all.K = 4;
  for (int i = 0; i < count; ++i) {
    const RegionalFeatureSet f = ComputeRegionalFeatures(net.Compute(Scene(1000 + i)), regions);
    all.n += f.n;
    all.data.insert(all.data.end(), f.data.begin(), f.data.end());
  }
  return all;
}

TEST(PlaceEncoderEndToEnd, SyntheticScenesWithoutFiles) {
  FeatureNetwork net(TinyNet(), TinySpec(), "pool");
  const RegionOptions regions{20, 1.0f};
  const FeatureMaps probe = net.Compute(Scene(0));
  ASSERT_EQ(probe.K, 4);
  ASSERT_EQ(probe.H, 16);
  ASSERT_EQ(probe.W, 16);

  const RegionalFeatureSet train = TrainingFeatures(net, regions, 8);
  ASSERT_GE(train.n, 100);
  KMeansOptions km;
  km.clusters = 8;
  const Vocabulary vocab({"tiny", "pool", regions.top_n, regions.step}, 8, 4,
                         KMeans(train.data.data(), train.n, 4, km).centroids);
  const PlaceEncoder enc(vocab, regions, VladOptions{});

  constexpr int kScenes = 6;
  std::vector<VladDescriptor> scene, revisit;
  for (int i = 0; i < kScenes; ++i) {
    scene.push_back(enc.Encode(net.Compute(Scene(i))));
    revisit.push_back(enc.Encode(net.Compute(Revisit(Scene(i), 100 + i))));
    ASSERT_FALSE(scene.back().empty()) << "scene " << i;
    EXPECT_NEAR(Score(scene[i], scene[i]), 1.0, 1e-5);  // unit norm
  }
  float min_margin = 2;
  for (int i = 0; i < kScenes; ++i)
    for (int j = 0; j < kScenes; ++j) {
      if (i == j) continue;
      const float same = Score(revisit[i], scene[i]), other = Score(revisit[i], scene[j]);
      EXPECT_GT(same, other) << "revisit of scene " << i << " scores " << same << " with it, " << other
                             << " with scene " << j;
      min_margin = std::min(min_margin, same - other);
    }
  std::printf("smallest margin same place - other place: %.3f\n", min_margin);
}

TEST(PlaceEncoderEndToEnd, Deterministic) {
  FeatureNetwork net(TinyNet(), TinySpec(), "pool");
  const RegionOptions regions{20, 1.0f};
  const RegionalFeatureSet train = TrainingFeatures(net, regions, 8);
  KMeansOptions km;
  km.clusters = 6;
  const KMeansResult a = KMeans(train.data.data(), train.n, 4, km), b = KMeans(train.data.data(), train.n, 4, km);
  ASSERT_EQ(a.centroids, b.centroids);
  const Vocabulary vocab({"tiny", "pool", 20, 1.0f}, 6, 4, a.centroids);
  const PlaceEncoder enc(vocab, regions, VladOptions{VladNormalization::kIntra, 0.5f});
  const VladDescriptor x = enc.Encode(net.Compute(Scene(2))), y = enc.Encode(net.Compute(Scene(2)));
  ASSERT_FALSE(x.empty());
  EXPECT_EQ(x.words, y.words);
  EXPECT_EQ(x.values, y.values);  // bit-identical
}

}  // namespace
}  // namespace vpr
