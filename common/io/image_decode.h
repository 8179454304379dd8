// Decoding an image file or an encoded image in memory to the 8-bit BGR cv::Mat the network takes,
// bounded and honest: the header's width x height is checked against a pixel limit before anything
// is decoded (a decompression bomb is refused), and a JPEG that libjpeg only warns about (truncated,
// corrupt data) is refused instead of being decoded half grey. Failures are values: one bad frame of a
// stream is counted and skipped, not an exception.
#pragma once

#include <opencv2/core.hpp>

#include <cstddef>
#include <cstdint>
#include <string>

namespace vpr {

// Default pixel limit (--max-pixels): 50 megapixels, about 150 MB once decoded to BGR.
constexpr uint64_t kDefaultMaxPixels = 50'000'000;

// An image, or why there is none.
struct DecodedImage {
  cv::Mat image;      // 8-bit BGR, owning its pixels
  std::string error;  // empty when image holds the picture
  bool ok() const { return error.empty(); }
};

// Decodes JPEG, PNG, BMP, PNM or TIFF bytes (io/image_header.h) with OpenCV, after checking the
// header (width x height <= max_pixels) and, for JPEG, that libjpeg reads the whole image without a
// warning (every warning means lost or invented pixels). `what` names the image in errors.
DecodedImage DecodeImage(const uint8_t* data, size_t size, uint64_t max_pixels, const std::string& what);

// The same for a file (a regular file, at most what an image within the limit can take: 8 bytes per
// pixel plus 1 MiB), read whole first; errors name the file.
DecodedImage ReadImageFile(const std::string& path, uint64_t max_pixels);

// Throws vpr::Error unless `max_pixels` is usable (>= 1), naming `flag`.
void CheckMaxPixels(uint64_t max_pixels, const std::string& flag);

}  // namespace vpr
