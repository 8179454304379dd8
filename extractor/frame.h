// One image on its way from an input source to the pipeline workers. The payload is kept in the
// form it arrived in (a file path, a decoded video frame, a wire sample) so that decoding runs on the
// workers, in parallel, not on the reader or the DDS listener thread.
#pragma once

#include <opencv2/core.hpp>
#include <cstdint>
#include <string>
#include <variant>

#include "CompressedImage.h"
#include "Image.h"
#include "extractor/expected.h"
#include "io/image_decode.h"

namespace vpr::extractor {

struct Frame {
  int source = 0;         // index of the input in ExtractorOptions::inputs
  int64_t frame = 0;      // folder index / video frame index / per-camera counter
  int64_t stamp_ns = 0;   // capture time (ns since the epoch, or since video start); 0 = unknown
  std::string metadata;   // carried to the Descriptor unchanged (e.g. {"file":"Image005.jpg"})
  std::variant<std::string,                          // image file to read
               cv::Mat,                              // already decoded (video, camera device)
               sensor_msgs::msg::Image,              // raw DDS camera sample
               sensor_msgs::msg::CompressedImage>    // compressed DDS camera sample
      payload;
};

// The frame's 8-bit BGR image, or why there is none (unreadable file, malformed sample, more than
// `max_pixels` pixels by its header, a damaged JPEG: io/image_decode.h).
Expected<cv::Mat> DecodeFrame(const Frame& frame, uint64_t max_pixels = kDefaultMaxPixels);

}  // namespace vpr::extractor
