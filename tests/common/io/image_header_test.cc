// Image headers read before decoding (common/io/image_header.h): the size of every supported format
// from files OpenCV wrote and from headers built by hand after the specifications, and refusals of
// what is cut short or of no known format.
#include "io/image_header.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "testing/png_bomb.h"

namespace vpr {
namespace {

ImageHeader Header(const std::vector<uint8_t>& bytes) {
  ImageHeader h;
  std::string error;
  EXPECT_TRUE(ReadImageHeader(bytes.data(), bytes.size(), &h, &error)) << error;
  return h;
}

std::string Refusal(const std::vector<uint8_t>& bytes) {
  ImageHeader h;
  std::string error;
  EXPECT_FALSE(ReadImageHeader(bytes.data(), bytes.size(), &h, &error)) << "read " << h.format;
  return error;
}

std::vector<uint8_t> Text(const std::string& s) { return std::vector<uint8_t>(s.begin(), s.end()); }

// Encoded by OpenCV, 37 x 23, in every format the readers know.
TEST(ImageHeader, SizeOfEveryFormatOpenCvWrites) {
  cv::Mat image(23, 37, CV_8UC3, cv::Scalar(10, 200, 30));
  for (const auto& [extension, format] : std::vector<std::pair<std::string, std::string>>{
           {".jpg", "JPEG"}, {".png", "PNG"}, {".bmp", "BMP"}, {".ppm", "PNM"}, {".tif", "TIFF"}}) {
    std::vector<uint8_t> bytes;
    ASSERT_TRUE(cv::imencode(extension, image, bytes));
    SCOPED_TRACE(extension);
    const ImageHeader h = Header(bytes);
    EXPECT_EQ(h.format, format);
    EXPECT_EQ(h.width, 37u);
    EXPECT_EQ(h.height, 23u);
    EXPECT_EQ(h.pixels(), 37u * 23u);
  }
  std::vector<uint8_t> grey;
  ASSERT_TRUE(cv::imencode(".pgm", cv::Mat(5, 9, CV_8UC1, cv::Scalar(7)), grey));
  EXPECT_EQ(Header(grey).width, 9u);
}

// Built by hand: what a bomb claims is read without looking further.
TEST(ImageHeader, HandBuiltHeaders) {
  const ImageHeader png = Header(testing::PngBomb(30000, 30000));
  EXPECT_EQ(png.format, "PNG");
  EXPECT_EQ(png.pixels(), 900000000u);
  // BMP, BITMAPINFOHEADER (40 bytes), 4000 x -3000 (top-down).
  std::vector<uint8_t> bmp = {'B', 'M', 0, 0, 0, 0, 0, 0, 0, 0, 54, 0, 0, 0, 40, 0, 0, 0};
  for (int32_t v : {4000, -3000}) for (int i = 0; i < 4; ++i) bmp.push_back(static_cast<uint8_t>(v >> (8 * i)));
  const ImageHeader b = Header(bmp);
  EXPECT_EQ(b.width, 4000u);
  EXPECT_EQ(b.height, 3000u);
  // BMP, OS/2 core header (12 bytes): u16 width and height.
  std::vector<uint8_t> core = {'B', 'M', 0, 0, 0, 0, 0, 0, 0, 0, 26, 0, 0, 0, 12, 0, 0, 0, 0x10, 0x27, 0x20, 0x4E,
                               1, 0, 24, 0};
  EXPECT_EQ(Header(core).pixels(), 10000u * 20000u);
  // PNM with comments and odd whitespace.
  const ImageHeader pnm = Header(Text("P6\n# made by hand\n  640\t# width\n480\n255\n"));
  EXPECT_EQ(pnm.width, 640u);
  EXPECT_EQ(pnm.height, 480u);
  EXPECT_EQ(Header(Text("P1 3 2 1 0 1 0 1 0")).pixels(), 6u);
}

TEST(ImageHeader, RefusesWhatItCannotRead) {
  EXPECT_NE(Refusal(Text("GIF89a\x01\x00\x01\x00")).find("not an image of a known format"), std::string::npos);
  EXPECT_NE(Refusal({}).find("no data"), std::string::npos);
  std::vector<uint8_t> png = testing::PngBomb(10, 10);
  png.resize(20);
  EXPECT_NE(Refusal(png).find("PNG header cut short"), std::string::npos);
  EXPECT_NE(Refusal({0xFF, 0xD8, 0xFF, 0xE0, 0x00}).find("JPEG header unreadable"), std::string::npos);
  EXPECT_NE(Refusal(Text("P6 640")).find("PNM header cut short"), std::string::npos);
  EXPECT_NE(Refusal(Text("P5 0 10 255")).find("zero size"), std::string::npos);
  EXPECT_NE(Refusal(Text("P5 99999999999 10 255")).find("impossible size"), std::string::npos);
  EXPECT_NE(Refusal(Text("II*\0garbage-not-an-ifd")).find("TIFF"), std::string::npos);
  // Every prefix of every format: refused or read, never a crash (the fuzz target goes further).
  cv::Mat image(23, 37, CV_8UC3, cv::Scalar(1, 2, 3));
  for (const std::string extension : {".jpg", ".png", ".bmp", ".ppm", ".tif"}) {
    std::vector<uint8_t> bytes;
    ASSERT_TRUE(cv::imencode(extension, image, bytes));
    for (size_t n = 0; n < std::min<size_t>(bytes.size(), 400); ++n) {
      ImageHeader h;
      std::string error;
      if (ReadImageHeader(bytes.data(), n, &h, &error)) {
        EXPECT_EQ(h.width, 37u) << extension << " cut to " << n;
      }
    }
  }
}

}  // namespace
}  // namespace vpr
