// The CNN front end (common/cnn/feature_network.h) on networks small enough to compute by hand: a 1x1
// convolution built in memory, and a weightless Caffe prototxt with an in-place ReLU written by the test.
#include "cnn/feature_network.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>

#include "testing/test_support.h"

namespace vpr {
namespace {

using testing::TempDir;

ModelSpec TinySpec(int width, int height) {
  ModelSpec s;
  s.name = "tiny";
  s.format = "caffe";
  s.input_width = width;
  s.input_height = height;
  s.default_blob = "conv";
  s.source_file = "tiny.model";
  return s;
}

// A 1x1 convolution, 3 -> 2 channels, on the BGR input:
//   out0 = 1*B + 0*G + 0*R + 0
//   out1 = 0.5*B - 1*G + 2*R + 10
// followed by a Flatten layer (a rank-2 blob).
cv::dnn::Net ConvNet() {
  cv::dnn::Net net;
  cv::dnn::LayerParams conv;
  conv.name = "conv";
  conv.type = "Convolution";
  conv.set("kernel_size", 1);
  conv.set("num_output", 2);
  conv.set("bias_term", true);
  const int shape[] = {2, 3, 1, 1};
  cv::Mat w(4, shape, CV_32F);
  const float wv[] = {1, 0, 0, 0.5f, -1, 2};
  std::copy(wv, wv + 6, w.ptr<float>());
  cv::Mat b = (cv::Mat_<float>(1, 2) << 0, 10);
  conv.blobs = {w, b};
  net.addLayerToPrev(conv.name, conv.type, conv);
  cv::dnn::LayerParams flat;
  flat.name = "flat";
  flat.type = "Flatten";
  net.addLayerToPrev(flat.name, flat.type, flat);
  return net;
}

// 3 x 4 BGR image with pixel (r, c) = (B, G, R) = (10r + c, 20 + r, 40 + 3c).
cv::Mat SmallImage() {
  cv::Mat img(3, 4, CV_8UC3);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) img.at<cv::Vec3b>(r, c) = cv::Vec3b(10 * r + c, 20 + r, 40 + 3 * c);
  return img;
}

float BlobAt(const cv::Mat& blob, int ch, int r, int c) {
  return blob.ptr<float>()[(ch * blob.size[2] + r) * blob.size[3] + c];
}

TEST(FeatureNetwork, PreprocessSubtractsMeanAndScales) {
  // Same size as the input: no resampling. value = (pixel - mean[ch]) * scale, channels B, G, R.
  ModelSpec spec = TinySpec(4, 3);
  spec.mean = {1, 2, 3};
  spec.scale = 0.5;
  const FeatureNetwork fn(ConvNet(), spec, "conv");
  const cv::Mat blob = fn.Preprocess(SmallImage());
  ASSERT_EQ(blob.dims, 4);
  EXPECT_EQ(blob.size[0], 1);
  EXPECT_EQ(blob.size[1], 3);
  EXPECT_EQ(blob.size[2], 3);
  EXPECT_EQ(blob.size[3], 4);
  // Pixel (2, 3): B = 23, G = 22, R = 49.
  EXPECT_FLOAT_EQ(BlobAt(blob, 0, 2, 3), (23 - 1) * 0.5f);
  EXPECT_FLOAT_EQ(BlobAt(blob, 1, 2, 3), (22 - 2) * 0.5f);
  EXPECT_FLOAT_EQ(BlobAt(blob, 2, 2, 3), (49 - 3) * 0.5f);
}

TEST(FeatureNetwork, PreprocessRgbOrderTakesMeanInNetworkOrder) {
  // channels = rgb: network channel 0 is R, and mean[0] is subtracted from it.
  ModelSpec spec = TinySpec(4, 3);
  spec.mean = {1, 2, 3};
  spec.swap_rb = true;
  const cv::Mat blob = FeatureNetwork(ConvNet(), spec, "conv").Preprocess(SmallImage());
  // Pixel (1, 2): B = 12, G = 21, R = 46.
  EXPECT_FLOAT_EQ(BlobAt(blob, 0, 1, 2), 46 - 1);
  EXPECT_FLOAT_EQ(BlobAt(blob, 1, 1, 2), 21 - 2);
  EXPECT_FLOAT_EQ(BlobAt(blob, 2, 1, 2), 12 - 3);
}

TEST(FeatureNetwork, PreprocessGreyAndAlphaImages) {
  const FeatureNetwork fn(ConvNet(), TinySpec(2, 1), "conv");
  const cv::Mat grey = (cv::Mat_<uint8_t>(1, 2) << 7, 200);
  const cv::Mat g = fn.Preprocess(grey);
  for (int ch = 0; ch < 3; ++ch) {
    EXPECT_EQ(BlobAt(g, ch, 0, 0), 7.f);
    EXPECT_EQ(BlobAt(g, ch, 0, 1), 200.f);
  }
  cv::Mat bgra(1, 2, CV_8UC4, cv::Scalar(1, 2, 3, 255));
  const cv::Mat a = fn.Preprocess(bgra);
  EXPECT_EQ(a.size[1], 3);
  EXPECT_EQ(BlobAt(a, 0, 0, 1), 1.f);
  EXPECT_EQ(BlobAt(a, 2, 0, 1), 3.f);
}

TEST(FeatureNetwork, PreprocessResizeModes) {
  // 8 x 4 image of four vertical bands two columns wide: 10 | 20 | 30 | 40. Input 2 x 2 with area averaging.
  //   plain: 8 -> 2 columns averages bands in pairs: (10+10+20+20)/4 = 15, (30+30+40+40)/4 = 35.
  //   center_crop: scale max(2/8, 2/4) = 1/2 -> 4 x 2 image 10 20 30 40, centre 2 columns: 20 30.
  cv::Mat img(4, 8, CV_8UC3);
  for (int c = 0; c < 8; ++c) img.col(c).setTo(cv::Scalar::all(10 * (c / 2 + 1)));
  ModelSpec spec = TinySpec(2, 2);
  spec.interpolation = "area";
  const cv::Mat plain = FeatureNetwork(ConvNet(), spec, "conv").Preprocess(img);
  spec.resize = ResizeMode::kCenterCrop;
  const cv::Mat crop = FeatureNetwork(ConvNet(), spec, "conv").Preprocess(img);
  for (int r = 0; r < 2; ++r) {
    EXPECT_EQ(BlobAt(plain, 1, r, 0), 15.f);
    EXPECT_EQ(BlobAt(plain, 1, r, 1), 35.f);
    EXPECT_EQ(BlobAt(crop, 1, r, 0), 20.f);
    EXPECT_EQ(BlobAt(crop, 1, r, 1), 30.f);
  }
}

TEST(FeatureNetwork, PreprocessRejectsUnusableImages) {
  const FeatureNetwork fn(ConvNet(), TinySpec(2, 2), "conv");
  EXPECT_VPR_ERROR(fn.Preprocess(cv::Mat()), "empty image");
  EXPECT_VPR_ERROR(fn.Preprocess(cv::Mat(2, 2, CV_16UC3, cv::Scalar::all(1))), "8-bit");
  EXPECT_VPR_ERROR(fn.Preprocess(cv::Mat(2, 2, CV_8UC2, cv::Scalar::all(1))), "channel count 2");
}

TEST(FeatureNetwork, ForwardComputesTheConvolution) {
  FeatureNetwork fn(ConvNet(), TinySpec(4, 3), "conv");
  const FeatureMaps m = fn.Compute(SmallImage());
  ASSERT_EQ(m.K, 2);
  ASSERT_EQ(m.H, 3);
  ASSERT_EQ(m.W, 4);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) {
      const float B = 10 * r + c, G = 20 + r, R = 40 + 3 * c;
      EXPECT_FLOAT_EQ(m.at(0, r, c), B);
      EXPECT_FLOAT_EQ(m.at(1, r, c), 0.5f * B - G + 2 * R + 10);  // e.g. (0,0): 0 - 20 + 80 + 10 = 70
    }
  EXPECT_FLOAT_EQ(m.at(1, 2, 3), 0.5f * 23 - 22 + 2 * 49 + 10);
  EXPECT_EQ(fn.blob(), "conv");
}

TEST(FeatureNetwork, DefaultBlobFromSpec) {
  const FeatureNetwork fn(ConvNet(), TinySpec(4, 3), "");
  EXPECT_EQ(fn.blob(), "conv");
}

TEST(FeatureNetwork, UnknownBlobNamesIt) {
  EXPECT_VPR_ERROR(FeatureNetwork(ConvNet(), TinySpec(4, 3), "conv9"), "conv9", "tiny", "conv");
}

TEST(FeatureNetwork, RankTwoBlobRejected) {
  FeatureNetwork fn(ConvNet(), TinySpec(4, 3), "flat");
  EXPECT_VPR_ERROR(fn.Compute(SmallImage()), "flat", "rank 2");
}

TEST(FeatureNetwork, NonnegativeCheckCatchesNegativeActivations) {
  // out1 at (0,0) is 70, but with mean 100 on every channel out0 = B - 100 < 0.
  ModelSpec spec = TinySpec(4, 3);
  spec.mean = {100, 100, 100};
  spec.nonnegative_blobs = {"conv"};
  FeatureNetwork fn(ConvNet(), spec, "conv");
  EXPECT_VPR_ERROR(fn.Compute(SmallImage()), "conv", "minimum", "layer.conv");
  // Without negative activations the check passes.
  spec.mean = {0, 0, 0};
  FeatureNetwork ok(ConvNet(), spec, "conv");
  EXPECT_NO_THROW(ok.Compute(SmallImage()));
}

// A Caffe net with no weights: Input 1x3x4x4 -> 2x2/2 max pooling "pool" -> in-place ReLU "relu_pool".
const char* kPrototxt =
    "name: \"pool_relu\"\n"
    "layer { name: \"data\" type: \"Input\" top: \"data\" input_param { shape { dim: 1 dim: 3 dim: 4 dim: 4 } } }\n"
    "layer { name: \"pool\" type: \"Pooling\" bottom: \"data\" top: \"pool\"\n"
    "        pooling_param { pool: MAX kernel_size: 2 stride: 2 } }\n"
    "layer { name: \"relu_pool\" type: \"ReLU\" bottom: \"pool\" top: \"pool\" }\n";

// 4 x 4 grey image; with mean 128 and scale 0.5 the 2x2 window maxima become
//   top-left  max 127 -> -0.5   top-right    max 200 -> 36
//   bot-left  max  40 -> -44    bottom-right max 255 -> 63.5
cv::Mat PoolImage() {
  return (cv::Mat_<uint8_t>(4, 4) << 100, 110, 200, 120,  //
          90, 127, 130, 140,                              //
          10, 20, 255, 128,                               //
          30, 40, 129, 127);
}

// Writes the prototxt, an empty caffemodel (OpenCV reads it as a net without weights) and a spec.
std::string WritePoolModel(const TempDir& dir, const std::string& extra) {
  dir.Write("pool.prototxt", kPrototxt);
  dir.Write("empty.caffemodel", "");
  return dir.Write("pool.model", "name = pool_relu\ndescription = test\nformat = caffe\ndir = " + dir.path() +
                                     "\nconfig = pool.prototxt\nweights = empty.caffemodel\ninput_size = 4 4\n"
                                     "mean = 128 128 128\nscale = 0.5\nblob = pool\n" +
                                     extra);
}

TEST(FeatureNetwork, CaffeInPlaceReluReadThroughItsLayer) {
  // layer.pool = relu_pool reads the blob after its in-place ReLU: max(0, .) of the window maxima.
  TempDir dir;
  const ModelSpec spec = ReadModelSpec(WritePoolModel(dir, "layer.pool = relu_pool\nnonnegative = pool\n"));
  FeatureNetwork fn(spec);
  const FeatureMaps m = fn.Compute(PoolImage());
  ASSERT_EQ(m.K, 3);
  ASSERT_EQ(m.H, 2);
  ASSERT_EQ(m.W, 2);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(m.at(k, 0, 0), 0.f);
    EXPECT_EQ(m.at(k, 0, 1), 36.f);
    EXPECT_EQ(m.at(k, 1, 0), 0.f);
    EXPECT_EQ(m.at(k, 1, 1), 63.5f);
  }
  EXPECT_GE(*std::min_element(m.data.begin(), m.data.end()), 0.f);
}

TEST(FeatureNetwork, CaffeInPlaceReluMissedIsCaught) {
  // Without the layer mapping OpenCV's layer "pool" is the value before the ReLU (minimum -44), which the
  // nonnegative check rejects, pointing at the spec's layer.pool.
  TempDir dir;
  const ModelSpec unchecked = ReadModelSpec(WritePoolModel(dir, ""));
  FeatureNetwork raw(unchecked);
  const FeatureMaps m = raw.Compute(PoolImage());
  EXPECT_EQ(*std::min_element(m.data.begin(), m.data.end()), -44.f);
  const ModelSpec checked = ReadModelSpec(WritePoolModel(dir, "nonnegative = pool\n"));
  FeatureNetwork fn(checked);
  EXPECT_VPR_ERROR(fn.Compute(PoolImage()), "pool", "-44", "layer.pool", "pool.model");
}

TEST(FeatureNetwork, SpecFilesMissingOrUnreadable) {
  TempDir dir;
  ModelSpec spec = ReadModelSpec(WritePoolModel(dir, ""));
  spec.weights = "absent.caffemodel";
  EXPECT_VPR_ERROR(FeatureNetwork{spec}, "absent.caffemodel", "weights", "pool_relu");
  spec = ReadModelSpec(WritePoolModel(dir, ""));
  spec.config = "absent.prototxt";
  EXPECT_VPR_ERROR(FeatureNetwork{spec}, "absent.prototxt", "prototxt");
  dir.Write("broken.prototxt", "layer { name: \"data\" type: ");
  spec.config = "broken.prototxt";
  EXPECT_VPR_ERROR(FeatureNetwork{spec}, "pool_relu", "could not read");
  spec = ReadModelSpec(WritePoolModel(dir, ""));
  EXPECT_VPR_ERROR(FeatureNetwork(spec, "nosuch"), "nosuch");
}

TEST(FeatureNetwork, ReadImage) {
  TempDir dir;
  EXPECT_VPR_ERROR(ReadImage(dir.File("absent.jpg")), dir.File("absent.jpg"), "does not exist");
  const std::string text = dir.Write("text.jpg", "this is not a JPEG file");
  EXPECT_VPR_ERROR(ReadImage(text), text, "not an image of a known format");
  const std::string empty = dir.Write("empty.png", "");
  EXPECT_VPR_ERROR(ReadImage(empty), empty);
  // A real PNG (lossless) reads back as the same 8-bit BGR pixels; a grey one comes back as BGR.
  const std::string png = dir.File("small.png");
  ASSERT_TRUE(cv::imwrite(png, SmallImage()));
  const cv::Mat back = ReadImage(png);
  ASSERT_EQ(back.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(back, SmallImage(), cv::NORM_INF), 0.0);
  const std::string grey = dir.File("grey.png");
  ASSERT_TRUE(cv::imwrite(grey, PoolImage()));
  EXPECT_EQ(ReadImage(grey).type(), CV_8UC3);
  // The pixel limit: 4 x 3 = 12 pixels pass a limit of 12, not one of 11.
  EXPECT_EQ(ReadImage(png, 12).cols, 4);
  EXPECT_VPR_ERROR(ReadImage(png, 11), png, "PNG of 4x3 = 12 pixels exceeds the limit of 11");
}

}  // namespace
}  // namespace vpr
