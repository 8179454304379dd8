// The encodings of real ROS 2 camera drivers (extractor/image_from_wire.h) on hand-made images, the
// expected BGR pixels worked out here by hand, not by OpenCV's converters:
// - 8UC1 / 8UC3: cv_bridge's reading, grey and BGR;
// - yuv422 (= uyvy, bytes U Y0 V Y1) and yuv422_yuy2 (= yuyv, Y0 U Y1 V): BT.601 video range,
//   R = 1.164 (Y-16) + 1.596 (V-128), G = 1.164 (Y-16) - 0.391 (U-128) - 0.813 (V-128),
//   B = 1.164 (Y-16) + 2.018 (U-128), within 1 of the rounded value (OpenCV works in fixed point);
// - the four Bayer patterns: a mosaic of one colour demosaics to that colour everywhere, and a
//   pattern read as another would swap red and blue;
// - 16-bit grey and colour at 8, 10, 12 and 16 bits: scaled by 255 / (2^b - 1) of the sensor depth
//   b the image's largest value implies, so a 12-bit sensor's 4095 is 255, not 15.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "extractor/image_from_wire.h"

namespace vpr::extractor {
namespace {

sensor_msgs::msg::Image Raw(uint32_t width, uint32_t height, const std::string& encoding, uint32_t step,
                            std::vector<uint8_t> data, bool big_endian = false) {
  sensor_msgs::msg::Image m;
  m.width(width);
  m.height(height);
  m.encoding(encoding);
  m.step(step);
  m.is_bigendian(big_endian ? 1 : 0);
  m.data(std::move(data));
  return m;
}

using Bgr = std::array<int, 3>;

Bgr Px(const cv::Mat& m, int r, int c) {
  const cv::Vec3b v = m.at<cv::Vec3b>(r, c);
  return {v[0], v[1], v[2]};
}

cv::Mat Decoded(const sensor_msgs::msg::Image& image) {
  const Expected<cv::Mat> m = ImageFromWire(image);
  EXPECT_TRUE(m.ok()) << image.encoding() << ": " << m.error();
  if (!m.ok()) return {};
  EXPECT_EQ(m.value().type(), CV_8UC3) << image.encoding();
  EXPECT_EQ(m.value().cols, static_cast<int>(image.width())) << image.encoding();
  EXPECT_EQ(m.value().rows, static_cast<int>(image.height())) << image.encoding();
  return m.value();
}

// BT.601 video range by the formula (the header comment), rounded to 0..255.
Bgr Yuv(int y, int u, int v) {
  const double yy = 1.164 * (y - 16);
  auto clamp = [](double x) { return static_cast<int>(std::lround(std::min(255.0, std::max(0.0, x)))); };
  return {clamp(yy + 2.018 * (u - 128)), clamp(yy - 0.391 * (u - 128) - 0.813 * (v - 128)),
          clamp(yy + 1.596 * (v - 128))};
}

void ExpectNear(const Bgr& got, const Bgr& want, const std::string& what) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 1) << what << " channel " << c;
}

TEST(ImageEncodings, EightBitUntypedAreGreyAndBgr) {
  const cv::Mat grey = Decoded(Raw(2, 1, "8UC1", 2, {9, 200}));
  EXPECT_EQ(Px(grey, 0, 0), (Bgr{9, 9, 9}));
  EXPECT_EQ(Px(grey, 0, 1), (Bgr{200, 200, 200}));
  const cv::Mat bgr = Decoded(Raw(1, 1, "8UC3", 3, {1, 2, 3}));
  EXPECT_EQ(Px(bgr, 0, 0), (Bgr{1, 2, 3}));
}

// Three pixel pairs: grey (U = V = 128; Y 126 and 235), blue-ish (U 200), red-ish (V 200).
TEST(ImageEncodings, Yuv422InBothByteOrders) {
  // By hand: Y 126 -> 1.164 x 110 = 128.0; Y 235 -> 254.9; (Y 100, U 200, V 128) -> B 97.8 + 145.3 =
  // 243.1, G 97.8 - 28.2 = 69.6, R 97.8; (Y 100, U 128, V 200) -> B 97.8, G 97.8 - 58.5 = 39.2, R 97.8 + 114.9.
  const std::vector<Bgr> want = {{128, 128, 128}, {255, 255, 255}, {243, 70, 98},
                                 {243, 70, 98},   {98, 39, 213},   {98, 39, 213}};
  EXPECT_EQ(Yuv(126, 128, 128), want[0]);
  EXPECT_EQ(Yuv(235, 128, 128), want[1]);
  EXPECT_EQ(Yuv(100, 200, 128), want[2]);
  EXPECT_EQ(Yuv(100, 128, 200), want[4]);
  const std::vector<uint8_t> uyvy = {128, 126, 128, 235, 200, 100, 128, 100, 128, 100, 200, 100};
  const std::vector<uint8_t> yuyv = {126, 128, 235, 128, 100, 200, 100, 128, 100, 128, 100, 200};
  for (const auto& [encoding, bytes] : std::vector<std::pair<std::string, std::vector<uint8_t>>>{
           {"yuv422", uyvy}, {"uyvy", uyvy}, {"yuv422_yuy2", yuyv}, {"yuyv", yuyv}}) {
    const cv::Mat m = Decoded(Raw(6, 1, encoding, 12, bytes));
    if (m.empty()) continue;
    for (int c = 0; c < 6; ++c)
      ExpectNear(Px(m, 0, c), want[static_cast<size_t>(c)], encoding + " pixel " + std::to_string(c));
  }
}

TEST(ImageEncodings, Yuv422NeedsAnEvenWidth) {
  const auto m = ImageFromWire(Raw(3, 1, "yuv422", 6, std::vector<uint8_t>(6, 128)));
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error(), "yuv422 needs an even width, got 3");
}

// A 4x4 mosaic of R 200, G 100, B 50 laid out as the encoding says: every pixel is (B, G, R) =
// (50, 100, 200) after demosaicing, borders included.
TEST(ImageEncodings, EachBayerPatternGivesItsColourBack) {
  const uint8_t R = 200, G = 100, B = 50;
  const std::vector<std::pair<std::string, std::array<uint8_t, 4>>> patterns = {
      {"bayer_rggb8", {R, G, G, B}},  // row 0: R G, row 1: G B
      {"bayer_bggr8", {B, G, G, R}},
      {"bayer_gbrg8", {G, B, R, G}},
      {"bayer_grbg8", {G, R, B, G}}};
  for (const auto& [encoding, cell] : patterns) {
    std::vector<uint8_t> data(16);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) data[static_cast<size_t>(r * 4 + c)] = cell[static_cast<size_t>((r % 2) * 2 + c % 2)];
    const cv::Mat m = Decoded(Raw(4, 4, encoding, 4, data));
    if (m.empty()) continue;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c)
        EXPECT_EQ(Px(m, r, c), (Bgr{B, G, R})) << encoding << " at (" << r << ", " << c << ")";
  }
  EXPECT_FALSE(ImageFromWire(Raw(1, 4, "bayer_rggb8", 1, std::vector<uint8_t>(4, 0))).ok()) << "not even one 2x2 cell";
}

TEST(ImageEncodings, SensorBitsIsTheSmallestDepthHoldingTheLargestValue) {
  EXPECT_EQ(SensorBits(0), 8);
  EXPECT_EQ(SensorBits(255), 8);
  EXPECT_EQ(SensorBits(256), 10);
  EXPECT_EQ(SensorBits(1023), 10);
  EXPECT_EQ(SensorBits(1024), 12);
  EXPECT_EQ(SensorBits(4095), 12);
  EXPECT_EQ(SensorBits(4096), 14);
  EXPECT_EQ(SensorBits(16383), 14);
  EXPECT_EQ(SensorBits(16384), 16);
  EXPECT_EQ(SensorBits(65535), 16);
}

// Little-endian 16-bit values as bytes.
std::vector<uint8_t> Le(const std::vector<uint16_t>& values) {
  std::vector<uint8_t> out;
  for (uint16_t v : values) {
    out.push_back(static_cast<uint8_t>(v & 0xff));
    out.push_back(static_cast<uint8_t>(v >> 8));
  }
  return out;
}

TEST(ImageEncodings, SixteenBitGreyIsScaledByTheSensorDepth) {
  // 12 bits (largest 4095): 4095 -> 255, 2048 x 255 / 4095 = 127.5 -> 128, 16 -> 1.0 -> 1.
  for (const std::string encoding : {"mono16", "16UC1"}) {
    const cv::Mat m12 = Decoded(Raw(4, 1, encoding, 8, Le({0, 16, 2048, 4095})));
    if (m12.empty()) continue;
    EXPECT_EQ(Px(m12, 0, 0), (Bgr{0, 0, 0})) << encoding;
    EXPECT_EQ(Px(m12, 0, 1), (Bgr{1, 1, 1})) << encoding;
    EXPECT_EQ(Px(m12, 0, 2), (Bgr{128, 128, 128})) << encoding;
    EXPECT_EQ(Px(m12, 0, 3), (Bgr{255, 255, 255})) << encoding << ": a 12-bit full scale is white, not 15";
  }
  // 10 bits: 512 x 255 / 1023 = 127.6 -> 128, 1023 -> 255.
  const cv::Mat m10 = Decoded(Raw(2, 1, "mono16", 4, Le({512, 1023})));
  EXPECT_EQ(Px(m10, 0, 0), (Bgr{128, 128, 128}));
  EXPECT_EQ(Px(m10, 0, 1), (Bgr{255, 255, 255}));
  // Values of 8 bits stay as they are.
  const cv::Mat m8 = Decoded(Raw(2, 1, "mono16", 4, Le({100, 255})));
  EXPECT_EQ(Px(m8, 0, 0), (Bgr{100, 100, 100}));
  EXPECT_EQ(Px(m8, 0, 1), (Bgr{255, 255, 255}));
}

TEST(ImageEncodings, SixteenBitColourKeepsItsChannelsAndByteOrder) {
  // 12 bits, R 4095, G 0, B 2048 -> (B, G, R) = (128, 0, 255); a second pixel R 16, G 4095, B 1
  // -> (0.06 -> 0, 255, 1.0 -> 1).
  const cv::Mat rgb = Decoded(Raw(2, 1, "rgb16", 12, Le({4095, 0, 2048, 16, 4095, 1})));
  EXPECT_EQ(Px(rgb, 0, 0), (Bgr{128, 0, 255}));
  EXPECT_EQ(Px(rgb, 0, 1), (Bgr{0, 255, 1}));
  const cv::Mat bgr = Decoded(Raw(1, 1, "bgr16", 6, Le({2048, 0, 4095})));
  EXPECT_EQ(Px(bgr, 0, 0), (Bgr{128, 0, 255}));
  // Big-endian bytes 0f ff = 4095, 08 00 = 2048, 00 00 = 0 (read little-endian: 65295, 8, 0).
  const cv::Mat big = Decoded(Raw(1, 1, "bgr16", 6, {0x08, 0x00, 0x00, 0x00, 0x0f, 0xff}, true));
  EXPECT_EQ(Px(big, 0, 0), (Bgr{128, 0, 255}));
  const cv::Mat rgba = Decoded(Raw(1, 1, "rgba16", 8, Le({4095, 0, 2048, 77})));
  EXPECT_EQ(Px(rgba, 0, 0), (Bgr{128, 0, 255})) << "alpha dropped";
}

}  // namespace
}  // namespace vpr::extractor
