#include "extractor/frame.h"

#include <opencv2/imgcodecs.hpp>

#include "extractor/image_from_wire.h"

namespace vpr::extractor {

namespace {

Expected<cv::Mat> ReadImageFile(const std::string& path) {
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    return Expected<cv::Mat>::Failure("cannot read image file '" + path + "': " + e.what());
  }
  if (image.empty()) return Expected<cv::Mat>::Failure("cannot read or decode image file '" + path + "'");
  return image;
}

}  // namespace

Expected<cv::Mat> DecodeFrame(const Frame& frame) {
  struct Visitor {
    Expected<cv::Mat> operator()(const std::string& path) const { return ReadImageFile(path); }
    Expected<cv::Mat> operator()(const cv::Mat& image) const {
      if (image.empty()) return Expected<cv::Mat>::Failure("empty video frame");
      return image;
    }
    Expected<cv::Mat> operator()(const sensor_msgs::msg::Image& image) const { return ImageFromWire(image); }
    Expected<cv::Mat> operator()(const sensor_msgs::msg::CompressedImage& image) const {
      return ImageFromWire(image);
    }
  };
  return std::visit(Visitor{}, frame.payload);
}

}  // namespace vpr::extractor
