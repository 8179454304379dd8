// Traverses of image files (common/pipeline/traverse_encoder.h): per-thread networks, image order, errors
// naming the image; then the real model on Gardens Point frames when the shared data are present.
#include "pipeline/traverse_encoder.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <set>

#include "cnn/feature_network.h"
#include "testing/test_support.h"
#include "vlad/kmeans.h"

namespace vpr {
namespace {

using testing::TempDir;

// The weightless Caffe model of feature_network_test: 4x4 input, 2x2/2 max pooling, in-place ReLU read
// through its layer. Maps are 3 x 2 x 2 with values max(0, (window max - 128) / 2).
ModelSpec PoolModel(const TempDir& dir) {
  dir.Write("pool.prototxt",
            "layer { name: \"data\" type: \"Input\" top: \"data\" input_param { shape { dim: 1 dim: 3 dim: 4 dim: 4 } } }\n"
            "layer { name: \"pool\" type: \"Pooling\" bottom: \"data\" top: \"pool\"\n"
            "        pooling_param { pool: MAX kernel_size: 2 stride: 2 } }\n"
            "layer { name: \"relu_pool\" type: \"ReLU\" bottom: \"pool\" top: \"pool\" }\n");
  dir.Write("empty.caffemodel", "");
  return ReadModelSpec(dir.Write("pool.model", "name = pool_relu\nformat = caffe\ndir = " + dir.path() +
                                                   "\nconfig = pool.prototxt\nweights = empty.caffemodel\n"
                                                   "input_size = 4 4\nmean = 128 128 128\nscale = 0.5\nblob = pool\n"
                                                   "layer.pool = relu_pool\nnonnegative = pool\n"));
}

// Image i: grey 4x4, background 100 (below the mean: activation 0), with pixel (0,0) = 130 + 10 i, so map
// value (0,0) = (130 + 10 i - 128) / 2 = 1 + 5 i and the other three positions 0. Image 0 is all background.
std::vector<std::string> WriteImages(const TempDir& dir, int count) {
  std::vector<std::string> paths;
  for (int i = 0; i < count; ++i) {
    cv::Mat img(4, 4, CV_8UC1, cv::Scalar(100));
    if (i > 0) img.at<uint8_t>(0, 0) = static_cast<uint8_t>(130 + 10 * i);
    char name[32];
    std::snprintf(name, sizeof name, "Image%03d.png", i);
    paths.push_back(dir.File(name));
    EXPECT_TRUE(cv::imwrite(paths.back(), img));
  }
  return paths;
}

TraverseOptions Quiet(int threads) {
  TraverseOptions o;
  o.threads = threads;
  o.show_progress = false;
  return o;
}

TEST(TraverseEncoder, EveryImageOnceWithItsOwnMaps) {
  TempDir dir;
  const ModelSpec spec = PoolModel(dir);
  const std::vector<std::string> images = WriteImages(dir, 12);
  std::mutex m;
  std::multiset<size_t> seen;
  std::vector<float> corner(images.size(), -1.f);
  ForEachFeatureMaps(spec, "", images, Quiet(3), [&](size_t i, const FeatureMaps& maps) {
    std::lock_guard<std::mutex> lock(m);
    seen.insert(i);
    corner[i] = maps.at(1, 0, 0);
    EXPECT_EQ(maps.K, 3);
    EXPECT_EQ(maps.at(0, 1, 1), 0.f);
  });
  ASSERT_EQ(seen.size(), images.size());
  for (size_t i = 0; i < images.size(); ++i) {
    EXPECT_EQ(seen.count(i), 1u);
    EXPECT_EQ(corner[i], i == 0 ? 0.f : 1.f + 5.f * i) << images[i];  // (130 + 10 i - 128) / 2
  }
}

TEST(TraverseEncoder, CollectsRegionalFeaturesInImageOrder) {
  // q = 1, N = 5: image i > 0 has one region per map at (0,0) (value 1 + 5i, level 1 + 5i), box [0,1)x[0,1),
  // feature (1+5i, 1+5i, 1+5i); ties between the three maps are broken by map index. Image 0 has none.
  TempDir dir;
  const ModelSpec spec = PoolModel(dir);
  const std::vector<std::string> images = WriteImages(dir, 4);
  const RegionalFeatureSet f = CollectRegionalFeatures(spec, "", images, RegionOptions{5, 1.0f}, Quiet(2));
  EXPECT_EQ(f.K, 3);
  ASSERT_EQ(f.n, 9);  // 3 regions for each of images 1, 2, 3
  for (int row = 0; row < 9; ++row)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(f.data[row * 3 + k], 1.f + 5.f * (1 + row / 3)) << "row " << row;
}

TEST(TraverseEncoder, EncodesInImageOrderAndCountsEmpty) {
  // Words c0 = (0,0,0), c1 = (30,30,30). Image i's three features are (v,v,v), v = 1 + 5i: v = 6 and 11 are
  // nearer c0, v = 16 nearer c1 (16 - 0 > 30 - 16). Residual sums: image 1: 3 * 6 = 18 > 0, image 2: 33 > 0,
  // image 3: 3 * (16 - 30) = -42 < 0; after the signed root and L2, each value is +-1/sqrt3.
  TempDir dir;
  const ModelSpec spec = PoolModel(dir);
  const std::vector<std::string> images = WriteImages(dir, 4);
  const Vocabulary vocab({"pool_relu", "pool", 5, 1.0f}, 2, 3, {0, 0, 0, 30, 30, 30});
  const PlaceEncoder enc(vocab, RegionOptions{5, 1.0f}, VladOptions{});
  int zeros = -1;
  const std::vector<VladDescriptor> d = EncodeImages(spec, "", images, enc, Quiet(2), &zeros);
  ASSERT_EQ(d.size(), 4u);
  EXPECT_EQ(zeros, 1);  // image 0: all background
  EXPECT_TRUE(d[0].empty());
  EXPECT_EQ(d[1].words, (std::vector<WordId>{0}));
  EXPECT_EQ(d[2].words, (std::vector<WordId>{0}));
  EXPECT_EQ(d[3].words, (std::vector<WordId>{1}));
  const double r = 1 / std::sqrt(3.0);
  for (int i = 1; i < 4; ++i)
    for (float v : d[i].values) EXPECT_NEAR(v, i < 3 ? r : -r, 1e-6) << "image " << i;
}

TEST(TraverseEncoder, ErrorsNameTheImage) {
  TempDir dir;
  const ModelSpec spec = PoolModel(dir);
  std::vector<std::string> images = WriteImages(dir, 6);
  images[4] = dir.Write("Image004.jpg", "not a jpeg");
  EXPECT_VPR_ERROR(ForEachFeatureMaps(spec, "", images, Quiet(2), [](size_t, const FeatureMaps&) {}), "Image004.jpg");
  // A failure inside the callback is reported with the image too.
  images = WriteImages(dir, 3);
  EXPECT_VPR_ERROR(ForEachFeatureMaps(spec, "", images, Quiet(1),
                                      [](size_t i, const FeatureMaps&) {
                                        if (i == 2) Fail("callback failed");
                                      }),
                   "Image002.png", "callback failed");
  // A bad blob fails before any image is read.
  std::atomic<int> calls{0};
  EXPECT_VPR_ERROR(ForEachFeatureMaps(spec, "nosuch", images, Quiet(2), [&](size_t, const FeatureMaps&) { ++calls; }),
                   "nosuch");
  EXPECT_EQ(calls, 0);
}

// --- The real model on Gardens Point Walking ----------------------------------------------------------

std::string Frame(const std::string& traverse, int i) {
  char name[32];
  std::snprintf(name, sizeof name, "Image%03d.jpg", i);
  return testing::SharedDataDir() + "/datasets/gardens_point_walking/" + traverse + "/" + name;
}

bool HaveSharedData() {
  namespace fs = std::filesystem;
  const std::string root = testing::SharedDataDir();
  return fs::is_directory(root + "/models/squeezenet1.1_places365") &&
         fs::is_directory(root + "/datasets/gardens_point_walking/day_left");
}

TEST(TraverseEncoderSharedData, SqueezeNetFire6Shape) {
  if (!HaveSharedData())
    GTEST_SKIP() << "needs $VPR_SHARED_DIR/models/squeezenet1.1_places365 and Gardens Point (VPR_SHARED_DIR="
                 << testing::SharedDataDir() << ")";
  const ModelSpec spec = FindModelSpec("squeezenet1.1_places365");
  for (const std::string blob : {"fire6/concat", "fire7/concat"}) {
    FeatureNetwork net(spec, blob);
    EXPECT_EQ(net.blob(), blob);
    const FeatureMaps m = net.Compute(ReadImage(Frame("day_right", 0)));
    EXPECT_EQ(m.K, 384) << blob;  // 227 x 227 input: 384 x 13 x 13, the shape of AlexNet conv3
    EXPECT_EQ(m.H, 13) << blob;
    EXPECT_EQ(m.W, 13) << blob;
    // Night frames are 640x360, day 960x540: both go to 227 x 227.
    const FeatureMaps n = net.Compute(ReadImage(Frame("night_right", 0)));
    EXPECT_EQ(n.K * n.H * n.W, 384 * 13 * 13) << blob;
  }
}

TEST(TraverseEncoderSharedData, SamePlaceDayNightBeatsFarPlace) {
  if (!HaveSharedData())
    GTEST_SKIP() << "needs $VPR_SHARED_DIR/models/squeezenet1.1_places365 and Gardens Point (VPR_SHARED_DIR="
                 << testing::SharedDataDir() << ")";
  const ModelSpec spec = FindModelSpec("squeezenet1.1_places365");
  const RegionOptions regions{200, 1.0f};
  // V = 16 from six day_right frames spread over the traverse (1200 regional features).
  std::vector<std::string> train;
  for (int i : {0, 35, 70, 105, 140, 175}) train.push_back(Frame("day_right", i));
  const RegionalFeatureSet f = CollectRegionalFeatures(spec, "", train, regions, Quiet(2));
  ASSERT_EQ(f.n, 1200);
  ASSERT_EQ(f.K, 384);
  KMeansOptions km;
  km.clusters = 16;
  const Vocabulary vocab({spec.name, spec.default_blob, regions.top_n, regions.step}, 16, f.K,
                         KMeans(f.data.data(), f.n, f.K, km).centroids);
  const PlaceEncoder enc(vocab, regions, VladOptions{});
  // Query day_left frame i against night_right frame i (same place) and frame i + 100 (the other half of the
  // walk). Measured with this vocabulary (same / far): 40: 0.33 / -0.11, 60: 0.31 / 0.00, 120: 0.50 / 0.03,
  // 180: 0.34 / 0.06; other training frames gave margins of at least 0.2 for these four.
  const int frames[] = {40, 60, 120, 180};
  std::vector<std::string> queries, same, far;
  for (int i : frames) {
    queries.push_back(Frame("day_left", i));
    same.push_back(Frame("night_right", i));
    far.push_back(Frame("night_right", (i + 100) % 200));
  }
  const auto q = EncodeImages(spec, "", queries, enc, Quiet(2));
  const auto s = EncodeImages(spec, "", same, enc, Quiet(2));
  const auto d = EncodeImages(spec, "", far, enc, Quiet(2));
  for (size_t i = 0; i < q.size(); ++i) {
    const float same_score = Score(q[i], s[i]), far_score = Score(q[i], d[i]);
    std::printf("day_left %03d: night_right same %.3f, far (%03d) %.3f\n", frames[i], same_score,
                (frames[i] + 100) % 200, far_score);
    EXPECT_GT(same_score, far_score + 0.1f) << "frame " << frames[i];
  }
}

}  // namespace
}  // namespace vpr
