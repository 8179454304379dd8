#include "extractor/image_from_wire.h"

#include <cstdint>
#include <opencv2/imgproc.hpp>

#include "decode_guard.h"

namespace vpr::extractor {

namespace {

struct RawEncoding {
  const char* name;
  int cv_type;     // type of the wire pixels as a cv::Mat
  int to_bgr;      // cv::cvtColor code to BGR; -1 = already BGR
};

constexpr RawEncoding kEncodings[] = {
    {"bgr8", CV_8UC3, -1},
    {"rgb8", CV_8UC3, cv::COLOR_RGB2BGR},
    {"mono8", CV_8UC1, cv::COLOR_GRAY2BGR},
    {"bgra8", CV_8UC4, cv::COLOR_BGRA2BGR},
    {"rgba8", CV_8UC4, cv::COLOR_RGBA2BGR},
    {"mono16", CV_16UC1, cv::COLOR_GRAY2BGR},
};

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

}  // namespace

int BytesPerPixel(const std::string& encoding) {
  const RawEncoding* e = FindEncoding(encoding);
  return e ? static_cast<int>(CV_ELEM_SIZE(e->cv_type)) : 0;
}

Expected<cv::Mat> ImageFromWire(const sensor_msgs::msg::Image& image, uint64_t max_pixels) {
  if (image.encoding() == client::kUndecodableEncoding)
    return Expected<cv::Mat>::Failure("the sample could not be decoded (truncated, or not a sensor_msgs/Image)");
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

  // A header over the wire bytes (no copy); every branch below writes into a new owned Mat.
  const cv::Mat wire(static_cast<int>(height), static_cast<int>(width), e->cv_type,
                     const_cast<uint8_t*>(image.data().data()), static_cast<size_t>(step));
  cv::Mat bgr;
  if (e->cv_type == CV_16UC1) {
    cv::Mat native = wire;
    if ((image.is_bigendian() != 0) != HostIsBigEndian()) {
      native = wire.clone();
      for (int r = 0; r < native.rows; ++r) {
        auto* row = native.ptr<uint16_t>(r);
        for (int c = 0; c < native.cols; ++c) row[c] = static_cast<uint16_t>((row[c] >> 8) | (row[c] << 8));
      }
    }
    cv::Mat grey;
    native.convertTo(grey, CV_8U, 255.0 / 65535.0);  // full 16-bit range onto 0..255 (65535 -> 255)
    cv::cvtColor(grey, bgr, e->to_bgr);
  } else if (e->to_bgr < 0) {
    bgr = wire.clone();
  } else {
    cv::cvtColor(wire, bgr, e->to_bgr);
  }
  return bgr;
}

Expected<cv::Mat> ImageFromWire(const sensor_msgs::msg::CompressedImage& image, uint64_t max_pixels) {
  if (image.format() == client::kUndecodableEncoding) {
    return Expected<cv::Mat>::Failure(
        "the sample could not be decoded (truncated, or not a sensor_msgs/CompressedImage)");
  }
  const std::string format = image.format().empty() ? "unspecified format" : "format '" + image.format() + "'";
  if (image.data().empty()) return Expected<cv::Mat>::Failure("empty compressed image (" + format + ")");
  DecodedImage d = DecodeImage(image.data().data(), image.data().size(), max_pixels,
                               detail::Concat("compressed image (", format, ", ", image.data().size(), " bytes)"));
  if (!d.ok()) return Expected<cv::Mat>::Failure(std::move(d.error));
  return std::move(d.image);
}

}  // namespace vpr::extractor
