// Wire adapter for camera input: a ROS 2 sensor_msgs Image or CompressedImage to the 8-bit BGR
// cv::Mat the network takes. Malformed samples are normal on a live topic, so they come back as
// an error value (counted and logged by the caller), never as an exception.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "CompressedImage.h"
#include "Image.h"
#include "extractor/expected.h"
#include "io/image_decode.h"

namespace vpr::extractor {

// Raw encodings accepted (ROS 2 names): bgr8, rgb8, mono8, bgra8, rgba8, and mono16 (scaled to 8
// bits by 255/65535, honouring is_bigendian). Rejected with the reason: zero width or height, more
// than `max_pixels` pixels, an unknown encoding, step < width * bytes per pixel, data shorter than
// step * height. Rows may be padded (step > width * bytes per pixel); the padding is skipped. The
// result owns its pixels.
Expected<cv::Mat> ImageFromWire(const sensor_msgs::msg::Image& image, uint64_t max_pixels = kDefaultMaxPixels);

// JPEG, PNG, BMP, PNM or TIFF (io/image_decode.h; the format string is only used in messages).
// Rejected: empty data, a header that cannot be read or says more than `max_pixels` pixels (checked
// before decoding), a JPEG libjpeg warns about (truncated, corrupt), data that does not decode.
Expected<cv::Mat> ImageFromWire(const sensor_msgs::msg::CompressedImage& image,
                                uint64_t max_pixels = kDefaultMaxPixels);

// Bytes per pixel of a raw encoding; 0 when the encoding is not supported.
int BytesPerPixel(const std::string& encoding);

}  // namespace vpr::extractor
