// A CNN read through OpenCV DNN that turns an image into the K x H x W maps of one blob.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>
#include <string>

#include "cnn/feature_maps.h"
#include "cnn/model_spec.h"
#include "io/image_decode.h"

namespace vpr {

// Not thread-safe (OpenCV's Net keeps per-forward state): use one instance per thread.
class FeatureNetwork {
 public:
  // Loads the spec's files; blob empty = the spec's default. Throws naming the missing file or
  // unknown blob.
  FeatureNetwork(const ModelSpec& spec, const std::string& blob = "");
  // Wraps a network built in memory (tests) with the preprocessing of `spec`.
  FeatureNetwork(cv::dnn::Net net, const ModelSpec& spec, const std::string& blob);

  const ModelSpec& spec() const { return spec_; }
  const std::string& blob() const { return blob_; }
  // The underlying OpenCV network (inspection: layer names and shapes).
  cv::dnn::Net& net() { return net_; }

  // Stage 1: a BGR (or grey) 8-bit image to the network's input blob (resize, mean, scale, order).
  cv::Mat Preprocess(const cv::Mat& image) const;
  // Stage 2: forward pass to the feature blob. Throws when its output is not 1 x K x H x W, or
  // violates the spec's min >= 0 check.
  FeatureMaps Forward(const cv::Mat& input);
  FeatureMaps Compute(const cv::Mat& image) { return Forward(Preprocess(image)); }

 private:
  void ResolveLayer();
  ModelSpec spec_;
  std::string blob_;
  std::string layer_;
  cv::dnn::Net net_;
};

// Reads an image as 8-bit BGR (io/image_decode.h: header checked against `max_pixels` before
// decoding, damaged JPEGs refused); throws vpr::Error naming the file when it is missing, too large,
// damaged or cannot be decoded.
cv::Mat ReadImage(const std::string& path, uint64_t max_pixels = kDefaultMaxPixels);

}  // namespace vpr
