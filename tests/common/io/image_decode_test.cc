// Bounded, honest image decoding (common/io/image_decode.h): the same pixels as OpenCV for good
// images; refused, with the reason, a bomb (before decoding, within bounded memory), a truncated or
// corrupt JPEG that OpenCV alone would decode, and what is not an image.
#include "io/image_decode.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>

#include "io/atomic_file.h"
#include "testing/png_bomb.h"
#include "testing/test_support.h"

namespace vpr {
namespace {

using testing::TempDir;

cv::Mat Noise(int rows, int cols) {
  cv::Mat m(rows, cols, CV_8UC3);
  cv::randu(m, 0, 255);
  return m;
}

std::vector<uint8_t> Encoded(const std::string& extension, const cv::Mat& image) {
  std::vector<uint8_t> bytes;
  EXPECT_TRUE(cv::imencode(extension, image, bytes, {cv::IMWRITE_JPEG_QUALITY, 90}));
  return bytes;
}

DecodedImage Decode(const std::vector<uint8_t>& bytes, uint64_t max_pixels = kDefaultMaxPixels) {
  return DecodeImage(bytes.data(), bytes.size(), max_pixels, "test image");
}

TEST(ImageDecode, GoodImagesGiveOpenCvsOwnPixels) {
  const cv::Mat image = Noise(30, 41);
  for (const std::string extension : {".jpg", ".png", ".bmp", ".ppm", ".tif"}) {
    SCOPED_TRACE(extension);
    const std::vector<uint8_t> bytes = Encoded(extension, image);
    const DecodedImage d = Decode(bytes);
    ASSERT_TRUE(d.ok()) << d.error;
    EXPECT_EQ(d.image.type(), CV_8UC3);
    EXPECT_EQ(cv::norm(d.image, cv::imdecode(bytes, cv::IMREAD_COLOR), cv::NORM_INF), 0.0);
  }
}

TEST(ImageDecode, ThePixelLimitIsCheckedOnTheHeader) {
  const std::vector<uint8_t> png = Encoded(".png", Noise(30, 41));
  EXPECT_TRUE(Decode(png, 30 * 41).ok());
  const DecodedImage d = Decode(png, 30 * 41 - 1);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error, "test image: PNG of 41x30 = 1230 pixels exceeds the limit of 1229 (--max-pixels); not decoded");
  EXPECT_VPR_ERROR(CheckMaxPixels(0, "--max-pixels"), "--max-pixels must be at least 1, got 0");
}

uint64_t PeakRss() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<uint64_t>(u.ru_maxrss) * 1024;
}

// A real bomb: 1.5 MB that cv::imdecode would turn into 2.7 GB of BGR. Refused, and this process
// never grows by more than a few MB doing it.
TEST(ImageDecode, ABombIsRefusedWithinBoundedMemory) {
  const std::vector<uint8_t> bomb = testing::PngBomb(30000, 30000);
  ASSERT_LT(bomb.size(), 2u << 20);
  const uint64_t before = PeakRss();
  const DecodedImage d = Decode(bomb);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error, "test image: PNG of 30000x30000 = 900000000 pixels exceeds the limit of 50000000 (--max-pixels); "
                     "not decoded");
  EXPECT_LT(PeakRss() - before, uint64_t{16} << 20);
  // The same construction small enough to decode is a valid PNG: black, of the size it claims.
  const DecodedImage small = Decode(testing::PngBomb(300, 200));
  ASSERT_TRUE(small.ok()) << small.error;
  EXPECT_EQ(small.image.cols, 300);
  EXPECT_EQ(small.image.rows, 200);
  EXPECT_EQ(cv::countNonZero(small.image.reshape(1)), 0);
}

// libjpeg only warns about these and OpenCV returns a half-grey picture: refused here.
TEST(ImageDecode, TruncatedAndCorruptJpegsAreRefused) {
  const std::vector<uint8_t> jpeg = Encoded(".jpg", Noise(120, 160));
  for (size_t keep : {jpeg.size() * 3 / 10, jpeg.size() * 6 / 10, jpeg.size() - 2}) {
    const std::vector<uint8_t> cut(jpeg.begin(), jpeg.begin() + static_cast<long>(keep));
    SCOPED_TRACE("cut to " + std::to_string(keep) + " of " + std::to_string(jpeg.size()));
    ASSERT_FALSE(cv::imdecode(cut, cv::IMREAD_COLOR).empty()) << "OpenCV alone refuses it: the test proves nothing";
    const DecodedImage d = Decode(cut);
    ASSERT_FALSE(d.ok());
    EXPECT_NE(d.error.find("test image: damaged JPEG (Premature end of JPEG file); not used"), std::string::npos)
        << d.error;
  }
  for (uint8_t fill : {0x00, 0x55, 0xFF}) {
    std::vector<uint8_t> bad = jpeg;
    std::fill(bad.begin() + static_cast<long>(bad.size() / 2), bad.begin() + static_cast<long>(bad.size() / 2 + 64), fill);
    SCOPED_TRACE("64 bytes of " + std::to_string(fill));
    ASSERT_FALSE(cv::imdecode(bad, cv::IMREAD_COLOR).empty());
    const DecodedImage d = Decode(bad);
    ASSERT_FALSE(d.ok());
    EXPECT_NE(d.error.find("damaged JPEG (Corrupt JPEG data"), std::string::npos) << d.error;
  }
}

TEST(ImageDecode, TruncatedPngAndGarbageAreRefused) {
  std::vector<uint8_t> png = Encoded(".png", Noise(40, 40));
  png.resize(png.size() / 2);
  const DecodedImage cut = Decode(png);
  ASSERT_FALSE(cut.ok());
  EXPECT_NE(cut.error.find("cannot decode PNG"), std::string::npos) << cut.error;
  const std::vector<uint8_t> text = {'h', 'e', 'l', 'l', 'o'};
  EXPECT_NE(Decode(text).error.find("not an image of a known format"), std::string::npos);
}

TEST(ImageDecode, FilesAreReadBoundedAndRegularOnly) {
  TempDir dir;
  const std::string path = dir.File("a.jpg");
  const std::vector<uint8_t> jpeg = Encoded(".jpg", Noise(10, 12));
  WriteFileAtomically(path, jpeg);
  const DecodedImage d = ReadImageFile(path, kDefaultMaxPixels);
  ASSERT_TRUE(d.ok()) << d.error;
  EXPECT_EQ(cv::norm(d.image, cv::imread(path, cv::IMREAD_COLOR), cv::NORM_INF), 0.0);
  EXPECT_NE(ReadImageFile(path, 1).error.find("JPEG of 12x10 = 120 pixels exceeds the limit of 1"), std::string::npos);
  // Larger than any image within the limit could be (8 bytes a pixel + 1 MiB): not read.
  const std::string big = dir.File("big.jpg");
  WriteFileAtomically(big, jpeg);
  ASSERT_EQ(::truncate(big.c_str(), 2 << 20), 0);
  EXPECT_NE(ReadImageFile(big, 1).error.find("more than the 1048584 bytes"), std::string::npos);
  const std::string fifo = dir.File("fifo.jpg");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(ReadImageFile(fifo, kDefaultMaxPixels).error.find("is a FIFO"), std::string::npos);
  EXPECT_NE(ReadImageFile(dir.File("absent.jpg"), kDefaultMaxPixels).error.find("does not exist"), std::string::npos);
}

}  // namespace
}  // namespace vpr
