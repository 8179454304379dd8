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

// Raw encodings accepted (ROS 2 names, converted as cv_bridge converts them): bgr8, rgb8, mono8,
// bgra8, rgba8, 8UC1 (grey), 8UC3 (BGR); yuv422 = uyvy (UYVY) and yuv422_yuy2 = yuyv (YUYV), BT.601
// video range; bayer_rggb8, bayer_bggr8, bayer_gbrg8, bayer_grbg8 (bilinear demosaicing); and the
// 16-bit mono16, 16UC1, bgr16, rgb16, bgra16, rgba16 (honouring is_bigendian), scaled to 8 bits by
// the sensor's bit depth: 255 / (2^b - 1) for the smallest b of 8, 10, 12, 14, 16 that holds the
// image's largest value (SensorBits), so a 12-bit sensor's full scale 4095 gives 255 rather than the
// nearly black 15 a fixed 16-bit scale would. Rejected with the reason: zero width or height, more
// than `max_pixels` pixels, an unknown encoding, step < width * bytes per pixel, data shorter than
// step * height, an odd width (yuv422), less than 2x2 (Bayer). Rows may be padded (step > width *
// bytes per pixel); the padding is skipped. The result owns its pixels.
Expected<cv::Mat> ImageFromWire(const sensor_msgs::msg::Image& image, uint64_t max_pixels = kDefaultMaxPixels);

// JPEG, PNG, BMP, PNM or TIFF (io/image_decode.h; the format string is only used in messages).
// Rejected: empty data, a header that cannot be read or says more than `max_pixels` pixels (checked
// before decoding), a JPEG libjpeg warns about (truncated, corrupt), data that does not decode.
Expected<cv::Mat> ImageFromWire(const sensor_msgs::msg::CompressedImage& image,
                                uint64_t max_pixels = kDefaultMaxPixels);

// Bytes per pixel of a raw encoding (yuv422: 2); 0 when the encoding is not supported.
int BytesPerPixel(const std::string& encoding);

// The bit depth a 16-bit image whose largest value is `max_value` is taken to have: the smallest of
// 8, 10, 12, 14, 16 bits that holds it (4095 -> 12, 4096 -> 14). Chosen per image, from the pixels,
// because ROS 2's encodings do not say the sensor's depth: a 10-, 12- or 14-bit sensor fills its own
// range, and only a frame whose every pixel stays below a quarter of that range (a very dark one) is
// brightened.
int SensorBits(uint16_t max_value);

}  // namespace vpr::extractor
