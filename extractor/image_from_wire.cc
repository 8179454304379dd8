#include "extractor/image_from_wire.h"

#include <cstdint>
#include <opencv2/imgproc.hpp>

#include "dds/decode_guard.h"

namespace vpr::extractor {

namespace {

struct RawEncoding {
  const char* name;
  int cv_type;     // type of the wire pixels as a cv::Mat (16-bit ones are scaled to 8 bits first)
  int to_bgr;      // cv::cvtColor code to BGR, on the 8-bit pixels; -1 = already BGR
};

// ROS 2's names (sensor_msgs/image_encodings.hpp) and the conversions cv_bridge makes of them.
// OpenCV names a Bayer pattern by its second row's second and third pixels, hence the shift
// (bayer_rggb8 = COLOR_BayerBG2BGR). yuv422 is UYVY byte order, yuv422_yuy2 YUYV (BT.601, video range).
constexpr RawEncoding kEncodings[] = {
    {"bgr8", CV_8UC3, -1},
    {"rgb8", CV_8UC3, cv::COLOR_RGB2BGR},
    {"mono8", CV_8UC1, cv::COLOR_GRAY2BGR},
    {"bgra8", CV_8UC4, cv::COLOR_BGRA2BGR},
    {"rgba8", CV_8UC4, cv::COLOR_RGBA2BGR},
    {"8UC1", CV_8UC1, cv::COLOR_GRAY2BGR},
    {"8UC3", CV_8UC3, -1},  // cv_bridge's reading of an untyped 3-channel image: BGR
    {"yuv422", CV_8UC2, cv::COLOR_YUV2BGR_UYVY},
    {"uyvy", CV_8UC2, cv::COLOR_YUV2BGR_UYVY},
    {"yuv422_yuy2", CV_8UC2, cv::COLOR_YUV2BGR_YUY2},
    {"yuyv", CV_8UC2, cv::COLOR_YUV2BGR_YUY2},
    {"bayer_rggb8", CV_8UC1, cv::COLOR_BayerBG2BGR},
    {"bayer_bggr8", CV_8UC1, cv::COLOR_BayerRG2BGR},
    {"bayer_gbrg8", CV_8UC1, cv::COLOR_BayerGR2BGR},
    {"bayer_grbg8", CV_8UC1, cv::COLOR_BayerGB2BGR},
    {"mono16", CV_16UC1, cv::COLOR_GRAY2BGR},
    {"16UC1", CV_16UC1, cv::COLOR_GRAY2BGR},
    {"bgr16", CV_16UC3, -1},
    {"rgb16", CV_16UC3, cv::COLOR_RGB2BGR},
    {"bgra16", CV_16UC4, cv::COLOR_BGRA2BGR},
    {"rgba16", CV_16UC4, cv::COLOR_RGBA2BGR},
};

bool IsYuv422(int cv_type) { return cv_type == CV_8UC2; }
bool IsBayer(int to_bgr) {
  return to_bgr == cv::COLOR_BayerBG2BGR || to_bgr == cv::COLOR_BayerRG2BGR || to_bgr == cv::COLOR_BayerGR2BGR ||
         to_bgr == cv::COLOR_BayerGB2BGR;
}

const RawEncoding* FindEncoding(const std::string& name) {
  for (const auto& e : kEncodings)
    if (name == e.name) return &e;
  return nullptr;
}

std::string Supported() {
  std::string s;
  for (const auto& e : kEncodings) s += (s.empty() ? "" : ", ") + std::string(e.name);
  return s;
}

bool HostIsBigEndian() {
  const uint16_t one = 1;
  return *reinterpret_cast<const uint8_t*>(&one) == 0;
}

// 16-bit pixels in host byte order, as a new Mat when they must be swapped.
cv::Mat NativeOrder(const cv::Mat& wire, bool big_endian) {
  if (big_endian == HostIsBigEndian()) return wire;
  cv::Mat native = wire.clone();
  const int values = native.cols * native.channels();
  for (int r = 0; r < native.rows; ++r) {
    auto* row = native.ptr<uint16_t>(r);
    for (int c = 0; c < values; ++c) row[c] = static_cast<uint16_t>((row[c] >> 8) | (row[c] << 8));
  }
  return native;
}

}  // namespace

int SensorBits(uint16_t max_value) {
  for (int bits : {8, 10, 12, 14})
    if (max_value < (1u << bits)) return bits;
  return 16;
}

int BytesPerPixel(const std::string& encoding) {
  const RawEncoding* e = FindEncoding(encoding);
  return e ? static_cast<int>(CV_ELEM_SIZE(e->cv_type)) : 0;
}

Expected<cv::Mat> ImageFromWire(const sensor_msgs::msg::Image& image, uint64_t max_pixels) {
  if (dds::IsUndecodable(image)) {
    return Expected<cv::Mat>::Failure("the sample could not be decoded (truncated, or not a sensor_msgs/Image): " +
                                      image.encoding().substr(std::string(dds::kUndecodableImagePrefix).size()));
  }
  const uint64_t width = image.width(), height = image.height(), step = image.step();
  if (width == 0 || height == 0)
    return Expected<cv::Mat>::Failure(detail::Concat("zero-size image (", width, "x", height, ")"));
  if (width * height > max_pixels)
    return Expected<cv::Mat>::Failure(detail::Concat("image of ", width, "x", height, " = ", width * height,
                                                     " pixels exceeds the limit of ", max_pixels, " (--max-pixels)"));
  const RawEncoding* e = FindEncoding(image.encoding());
  if (e == nullptr)
    return Expected<cv::Mat>::Failure(
        detail::Concat("unsupported encoding '", image.encoding(), "' (supported: ", Supported(), ")"));
  // cv::Mat sizes are int; refuse what would not fit rather than wrap.
  if (width > (1u << 16) || height > (1u << 16))
    return Expected<cv::Mat>::Failure(detail::Concat("implausible image size ", width, "x", height));
  const uint64_t row_bytes = width * CV_ELEM_SIZE(e->cv_type);
  if (step < row_bytes)
    return Expected<cv::Mat>::Failure(detail::Concat("step ", step, " < width ", width, " x ",
                                                     CV_ELEM_SIZE(e->cv_type), " bytes per pixel (", image.encoding(),
                                                     ")"));
  // cv::Mat needs the row stride to be a whole number of channel values (mono16: even).
  if (step % CV_ELEM_SIZE1(e->cv_type) != 0)
    return Expected<cv::Mat>::Failure(detail::Concat("step ", step, " is not a multiple of ", CV_ELEM_SIZE1(e->cv_type),
                                                     " (", image.encoding(), ")"));
  if (image.data().size() < step * height)
    return Expected<cv::Mat>::Failure(detail::Concat("data holds ", image.data().size(), " bytes, step ", step,
                                                     " x height ", height, " needs ", step * height));
  // Two pixels share one U and one V sample; a Bayer pattern is 2x2.
  if (IsYuv422(e->cv_type) && width % 2 != 0)
    return Expected<cv::Mat>::Failure(detail::Concat(image.encoding(), " needs an even width, got ", width));
  if (IsBayer(e->to_bgr) && (width < 2 || height < 2))
    return Expected<cv::Mat>::Failure(detail::Concat(image.encoding(), " needs at least 2x2 pixels, got ", width, "x",
                                                     height));

  // A header over the wire bytes (no copy); every branch below writes into a new owned Mat.
  const cv::Mat wire(static_cast<int>(height), static_cast<int>(width), e->cv_type,
                     const_cast<uint8_t*>(image.data().data()), static_cast<size_t>(step));
  cv::Mat pixels = wire;  // 8-bit
  if (CV_MAT_DEPTH(e->cv_type) == CV_16U) {
    const cv::Mat native = NativeOrder(wire, image.is_bigendian() != 0);
    double max_value = 0;
    cv::minMaxLoc(native.reshape(1), nullptr, &max_value);
    const int bits = SensorBits(static_cast<uint16_t>(max_value));
    native.convertTo(pixels, CV_8U, 255.0 / static_cast<double>((1u << bits) - 1));  // rounds to nearest
  }
  cv::Mat bgr;
  if (e->to_bgr < 0) {
    bgr = pixels.data == wire.data ? pixels.clone() : pixels;
  } else {
    cv::cvtColor(pixels, bgr, e->to_bgr);
  }
  return bgr;
}

Expected<cv::Mat> ImageFromWire(const sensor_msgs::msg::CompressedImage& image, uint64_t max_pixels) {
  if (dds::IsUndecodable(image)) {
    return Expected<cv::Mat>::Failure(
        "the sample could not be decoded (truncated, or not a sensor_msgs/CompressedImage): " +
        image.format().substr(std::string(dds::kUndecodableImagePrefix).size()));
  }
  const std::string format = image.format().empty() ? "unspecified format" : "format '" + image.format() + "'";
  if (image.data().empty()) return Expected<cv::Mat>::Failure("empty compressed image (" + format + ")");
  DecodedImage d = DecodeImage(image.data().data(), image.data().size(), max_pixels,
                               detail::Concat("compressed image (", format, ", ", image.data().size(), " bytes)"));
  if (!d.ok()) return Expected<cv::Mat>::Failure(std::move(d.error));
  return std::move(d.image);
}

}  // namespace vpr::extractor
