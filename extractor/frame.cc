#include "extractor/frame.h"

#include "extractor/image_from_wire.h"
#include "io/image_decode.h"

namespace vpr::extractor {

namespace {

Expected<cv::Mat> FromDecoded(DecodedImage d) {
  if (!d.ok()) return Expected<cv::Mat>::Failure(std::move(d.error));
  return std::move(d.image);
}

}  // namespace

Expected<cv::Mat> DecodeFrame(const Frame& frame, uint64_t max_pixels) {
  struct Visitor {
    uint64_t max_pixels;
    Expected<cv::Mat> operator()(const std::string& path) const { return FromDecoded(ReadImageFile(path, max_pixels)); }
    Expected<cv::Mat> operator()(const cv::Mat& image) const {
      if (image.empty()) return Expected<cv::Mat>::Failure("empty video frame");
      return image;
    }
    Expected<cv::Mat> operator()(const sensor_msgs::msg::Image& image) const {
      return ImageFromWire(image, max_pixels);
    }
    Expected<cv::Mat> operator()(const sensor_msgs::msg::CompressedImage& image) const {
      return ImageFromWire(image, max_pixels);
    }
  };
  return std::visit(Visitor{max_pixels}, frame.payload);
}

}  // namespace vpr::extractor
