// Synthetic test images: filled rectangles and circles of random colours on a random background,
// reproducible from a seed (enough structure for the CNN to find regions).
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

namespace vpr::extractor_testing {

inline cv::Mat SyntheticImage(uint64_t seed, int width = 320, int height = 240) {
  cv::RNG rng(seed);
  auto colour = [&] { return cv::Scalar(rng.uniform(0, 256), rng.uniform(0, 256), rng.uniform(0, 256)); };
  cv::Mat m(height, width, CV_8UC3, colour());
  for (int i = 0; i < 25; ++i) {
    const cv::Point a(rng.uniform(0, width), rng.uniform(0, height));
    const cv::Point b(rng.uniform(0, width), rng.uniform(0, height));
    if (i % 3 == 0) {
      cv::circle(m, a, rng.uniform(5, height / 4), colour(), cv::FILLED);
    } else {
      cv::rectangle(m, a, b, colour(), cv::FILLED);
    }
  }
  return m;
}

// Writes SyntheticImage(seed) to `path` (format from the extension); returns the path.
inline std::string WriteSyntheticImage(const std::string& path, uint64_t seed) {
  cv::imwrite(path, SyntheticImage(seed));
  return path;
}

}  // namespace vpr::extractor_testing
