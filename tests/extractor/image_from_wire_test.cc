// image_from_wire: every encoding with hand-made pixels (expected BGR values written out by hand),
// row padding, every rejection, and compressed round trips through cv::imencode.
#include "extractor/image_from_wire.h"

#include "dds/decode_guard.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

namespace vpr::extractor {
namespace {

sensor_msgs::msg::Image Raw(uint32_t width, uint32_t height, const std::string& encoding, uint32_t step,
                            std::vector<uint8_t> data) {
  sensor_msgs::msg::Image m;
  m.width(width);
  m.height(height);
  m.encoding(encoding);
  m.step(step);
  m.data(std::move(data));
  return m;
}

// The BGR triple at (r, c).
std::array<int, 3> Px(const cv::Mat& m, int r, int c) {
  const cv::Vec3b v = m.at<cv::Vec3b>(r, c);
  return {v[0], v[1], v[2]};
}

void ExpectBgrShape(const Expected<cv::Mat>& m, int rows, int cols) {
  ASSERT_TRUE(m.ok()) << m.error();
  EXPECT_EQ(m.value().type(), CV_8UC3);
  EXPECT_EQ(m.value().rows, rows);
  EXPECT_EQ(m.value().cols, cols);
}

TEST(ImageFromWire, Rgb8TwoRowsThreeColumnsSwapsToBgr) {
  // Row 0: red, green, blue; row 1: (1,2,3), (4,5,6), (7,8,9) as R,G,B.
  const auto m = ImageFromWire(Raw(3, 2, "rgb8", 9,
                                   {255, 0, 0, 0, 255, 0, 0, 0, 255,  //
                                    1, 2, 3, 4, 5, 6, 7, 8, 9}));
  ExpectBgrShape(m, 2, 3);
  EXPECT_EQ(Px(m.value(), 0, 0), (std::array<int, 3>{0, 0, 255}));
  EXPECT_EQ(Px(m.value(), 0, 1), (std::array<int, 3>{0, 255, 0}));
  EXPECT_EQ(Px(m.value(), 0, 2), (std::array<int, 3>{255, 0, 0}));
  EXPECT_EQ(Px(m.value(), 1, 0), (std::array<int, 3>{3, 2, 1}));
  EXPECT_EQ(Px(m.value(), 1, 2), (std::array<int, 3>{9, 8, 7}));
}

TEST(ImageFromWire, Bgr8IsCopiedAsIs) {
  const auto m = ImageFromWire(Raw(2, 1, "bgr8", 6, {10, 20, 30, 40, 50, 60}));
  ExpectBgrShape(m, 1, 2);
  EXPECT_EQ(Px(m.value(), 0, 0), (std::array<int, 3>{10, 20, 30}));
  EXPECT_EQ(Px(m.value(), 0, 1), (std::array<int, 3>{40, 50, 60}));
}

TEST(ImageFromWire, Mono8RepeatsTheGreyLevel) {
  const auto m = ImageFromWire(Raw(2, 2, "mono8", 2, {0, 7, 128, 255}));
  ExpectBgrShape(m, 2, 2);
  EXPECT_EQ(Px(m.value(), 0, 1), (std::array<int, 3>{7, 7, 7}));
  EXPECT_EQ(Px(m.value(), 1, 0), (std::array<int, 3>{128, 128, 128}));
  EXPECT_EQ(Px(m.value(), 1, 1), (std::array<int, 3>{255, 255, 255}));
}

TEST(ImageFromWire, Bgra8AndRgba8DropAlpha) {
  const auto bgra = ImageFromWire(Raw(1, 1, "bgra8", 4, {1, 2, 3, 99}));
  ExpectBgrShape(bgra, 1, 1);
  EXPECT_EQ(Px(bgra.value(), 0, 0), (std::array<int, 3>{1, 2, 3}));
  const auto rgba = ImageFromWire(Raw(1, 1, "rgba8", 4, {1, 2, 3, 99}));
  ExpectBgrShape(rgba, 1, 1);
  EXPECT_EQ(Px(rgba.value(), 0, 0), (std::array<int, 3>{3, 2, 1}));
}

TEST(ImageFromWire, Mono16ScalesFullRangeToEightBits) {
  // Largest value 65535: a 16-bit image, 0 -> 0, 257 -> 1, 128*257 = 32896 -> 128, 65535 -> 255;
  // little-endian bytes.
  const auto m = ImageFromWire(Raw(4, 1, "mono16", 8, {0, 0, 0x01, 0x01, 0x80, 0x80, 0xff, 0xff}));
  ExpectBgrShape(m, 1, 4);
  EXPECT_EQ(Px(m.value(), 0, 0)[0], 0);
  EXPECT_EQ(Px(m.value(), 0, 1)[0], 1);
  EXPECT_EQ(Px(m.value(), 0, 2)[0], 128);
  EXPECT_EQ(Px(m.value(), 0, 3)[1], 255);
}

TEST(ImageFromWire, Mono16HonoursBigEndian) {
  // Read big-endian, bytes ff 00 are 65280 -> 254 and 00 ff are 255 -> 1 (read little-endian it would be 1, 254);
  // 65280 > 2^14 - 1: scaled as 16 bits.
  sensor_msgs::msg::Image big = Raw(2, 1, "mono16", 4, {0xff, 0x00, 0x00, 0xff});
  big.is_bigendian(1);
  const auto m = ImageFromWire(big);
  ExpectBgrShape(m, 1, 2);
  EXPECT_EQ(Px(m.value(), 0, 0)[0], 254);  // big-endian 0xff00 = 65280
  EXPECT_EQ(Px(m.value(), 0, 1)[0], 1);    // big-endian 0x00ff = 255
}

TEST(ImageFromWire, PaddedRowsSkipThePadding) {
  // 2x2 bgr8 with step 8: 2 padding bytes (0xEE) after each row.
  const auto m = ImageFromWire(Raw(2, 2, "bgr8", 8,
                                   {1, 2, 3, 4, 5, 6, 0xEE, 0xEE,  //
                                    7, 8, 9, 10, 11, 12, 0xEE, 0xEE}));
  ExpectBgrShape(m, 2, 2);
  EXPECT_EQ(Px(m.value(), 1, 0), (std::array<int, 3>{7, 8, 9}));
  EXPECT_EQ(Px(m.value(), 1, 1), (std::array<int, 3>{10, 11, 12}));
  EXPECT_TRUE(m.value().isContinuous());  // owns a compact copy, not a view of the wire bytes
}

TEST(ImageFromWire, ResultOwnsItsPixels) {
  auto wire = Raw(1, 1, "bgr8", 3, {1, 2, 3});
  const auto m = ImageFromWire(wire);
  wire.data()[0] = 200;
  EXPECT_EQ(Px(m.value(), 0, 0)[0], 1);
}

TEST(ImageFromWire, RejectsZeroSize) {
  const auto w = ImageFromWire(Raw(0, 2, "bgr8", 0, {}));
  EXPECT_FALSE(w.ok());
  EXPECT_NE(w.error().find("zero-size"), std::string::npos) << w.error();
  EXPECT_FALSE(ImageFromWire(Raw(2, 0, "bgr8", 6, {})).ok());
}

TEST(ImageFromWire, RejectsUnknownEncodingNamingIt) {
  const auto m = ImageFromWire(Raw(1, 1, "nv21", 2, {0, 0}));
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().find("'nv21'"), std::string::npos) << m.error();
  EXPECT_NE(m.error().find("bgr8"), std::string::npos) << m.error();  // lists what is supported
  EXPECT_FALSE(ImageFromWire(Raw(1, 1, "", 3, {0, 0, 0})).ok());
}

TEST(ImageFromWire, RejectsShortData) {
  // 2x2 rgb8 with step 6 needs 12 bytes.
  const auto m = ImageFromWire(Raw(2, 2, "rgb8", 6, std::vector<uint8_t>(11, 0)));
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().find("11 bytes"), std::string::npos) << m.error();
  EXPECT_NE(m.error().find("12"), std::string::npos) << m.error();
  // With padding the need is step * height: 2 rows of step 8 = 16 bytes, 14 is short.
  EXPECT_FALSE(ImageFromWire(Raw(2, 2, "rgb8", 8, std::vector<uint8_t>(14, 0))).ok());
  EXPECT_TRUE(ImageFromWire(Raw(2, 2, "rgb8", 8, std::vector<uint8_t>(16, 0))).ok());
}

TEST(ImageFromWire, RejectsStepBelowRowWidth) {
  const auto m = ImageFromWire(Raw(2, 2, "bgr8", 5, std::vector<uint8_t>(12, 0)));
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().find("step 5"), std::string::npos) << m.error();
  EXPECT_FALSE(ImageFromWire(Raw(3, 1, "mono16", 5, std::vector<uint8_t>(6, 0))).ok());
}

TEST(ImageFromWire, RejectsOddStepForMono16) {
  EXPECT_FALSE(ImageFromWire(Raw(1, 2, "mono16", 3, std::vector<uint8_t>(6, 0))).ok());
}

TEST(ImageFromWire, BytesPerPixel) {
  EXPECT_EQ(BytesPerPixel("bgr8"), 3);
  EXPECT_EQ(BytesPerPixel("mono8"), 1);
  EXPECT_EQ(BytesPerPixel("rgba8"), 4);
  EXPECT_EQ(BytesPerPixel("mono16"), 2);
  EXPECT_EQ(BytesPerPixel("bayer_rggb8"), 1);
  EXPECT_EQ(BytesPerPixel("yuv422"), 2);
  EXPECT_EQ(BytesPerPixel("rgb16"), 6);
  EXPECT_EQ(BytesPerPixel("32FC1"), 0);
}

cv::Mat Pattern() {
  // 8x6 with distinct colours per pixel, so a channel swap or shift would show.
  cv::Mat m(6, 8, CV_8UC3);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) m.at<cv::Vec3b>(r, c) = cv::Vec3b(r * 40, c * 30, 200 - r * 10 - c * 5);
  return m;
}

sensor_msgs::msg::CompressedImage Compressed(const std::string& format, std::vector<uint8_t> bytes) {
  sensor_msgs::msg::CompressedImage m;
  m.format(format);
  m.data(std::move(bytes));
  return m;
}

TEST(ImageFromWire, PngRoundTripIsExact) {
  const cv::Mat original = Pattern();
  std::vector<uint8_t> png;
  ASSERT_TRUE(cv::imencode(".png", original, png));
  const auto m = ImageFromWire(Compressed("png", png));
  ExpectBgrShape(m, 6, 8);
  EXPECT_EQ(cv::norm(m.value(), original, cv::NORM_INF), 0.0);
}

TEST(ImageFromWire, JpegRoundTripIsClose) {
  const cv::Mat original = Pattern();
  std::vector<uint8_t> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", original, jpeg, {cv::IMWRITE_JPEG_QUALITY, 100}));
  const auto m = ImageFromWire(Compressed("jpeg", jpeg));
  ExpectBgrShape(m, 6, 8);
  // JPEG is lossy (chroma subsampling): close, and a channel swap (differences of 100+) would fail.
  EXPECT_LT(cv::norm(m.value(), original, cv::NORM_INF), 40.0);
  EXPECT_LT(cv::norm(m.value(), original, cv::NORM_L1) / original.total() / 3, 6.0);
}

TEST(ImageFromWire, RejectsCorruptOrEmptyCompressedData) {
  const auto garbage = ImageFromWire(Compressed("jpeg", {0x12, 0x34, 0x56, 0x78, 0x9a}));
  ASSERT_FALSE(garbage.ok());
  EXPECT_NE(garbage.error().find("not an image of a known format"), std::string::npos) << garbage.error();
  EXPECT_NE(garbage.error().find("'jpeg'"), std::string::npos) << garbage.error();
  // A JPEG cut to its first 20 bytes: the header starts right but there is no image.
  std::vector<uint8_t> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", Pattern(), jpeg));
  jpeg.resize(20);
  EXPECT_FALSE(ImageFromWire(Compressed("jpeg", jpeg)).ok());
  const auto empty = ImageFromWire(Compressed("png", {}));
  ASSERT_FALSE(empty.ok());
  EXPECT_NE(empty.error().find("empty"), std::string::npos) << empty.error();
}

// A sample the decode guard marked (it did not decode) is refused as such.
TEST(ImageFromWire, RefusesASampleThatDidNotDecode) {
  sensor_msgs::msg::Image raw;
  dds::MarkUndecodable(raw, "cut inside data");
  const auto r = ImageFromWire(raw);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error(), "the sample could not be decoded (truncated, or not a sensor_msgs/Image): cut inside data");
  sensor_msgs::msg::CompressedImage compressed;
  dds::MarkUndecodable(compressed, "cut inside data");
  EXPECT_EQ(ImageFromWire(compressed).error(),
            "the sample could not be decoded (truncated, or not a sensor_msgs/CompressedImage): cut inside data");
}

// A truncated or corrupt JPEG, which libjpeg decodes anyway with a warning (OpenCV returns a picture),
// is a failed frame.
TEST(ImageFromWire, TruncatedOrCorruptJpegIsRefused) {
  cv::Mat noise(48, 64, CV_8UC3);
  cv::randu(noise, 0, 255);
  std::vector<uint8_t> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", noise, jpeg, {cv::IMWRITE_JPEG_QUALITY, 90}));
  std::vector<uint8_t> cut(jpeg.begin(), jpeg.begin() + static_cast<long>(jpeg.size() * 6 / 10));
  ASSERT_FALSE(cv::imdecode(cut, cv::IMREAD_COLOR).empty()) << "OpenCV alone no longer decodes it: the test proves nothing";
  const auto truncated = ImageFromWire(Compressed("jpeg", cut));
  ASSERT_FALSE(truncated.ok());
  EXPECT_NE(truncated.error().find("damaged JPEG (Premature end of JPEG file)"), std::string::npos) << truncated.error();
  std::vector<uint8_t> corrupt = jpeg;
  std::fill(corrupt.begin() + static_cast<long>(corrupt.size() / 2), corrupt.begin() + static_cast<long>(corrupt.size() / 2 + 64), 0x55);
  const auto c = ImageFromWire(Compressed("jpeg", corrupt));
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().find("damaged JPEG (Corrupt JPEG data"), std::string::npos) << c.error();
}

// Images larger than the pixel limit, compressed or raw, are refused from their header: the raw one
// here carries no pixel data at all, so refusing it proves nothing was allocated or read for it.
TEST(ImageFromWire, PixelLimitRefusesLargeImagesBeforeDecoding) {
  std::vector<uint8_t> png;
  ASSERT_TRUE(cv::imencode(".png", Pattern(), png));
  EXPECT_TRUE(ImageFromWire(Compressed("png", png), 48).ok());  // 8 x 6
  const auto over = ImageFromWire(Compressed("png", png), 47);
  ASSERT_FALSE(over.ok());
  EXPECT_NE(over.error().find("PNG of 8x6 = 48 pixels exceeds the limit of 47 (--max-pixels); not decoded"),
            std::string::npos)
      << over.error();
  sensor_msgs::msg::Image raw;
  raw.width(30000);
  raw.height(30000);
  raw.encoding("bgr8");
  raw.step(90000);
  const auto bomb = ImageFromWire(raw);
  ASSERT_FALSE(bomb.ok());
  EXPECT_NE(bomb.error().find("30000x30000 = 900000000 pixels exceeds the limit of 50000000"), std::string::npos)
      << bomb.error();
}

}  // namespace
}  // namespace vpr::extractor
