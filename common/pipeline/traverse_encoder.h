// Running the network and the encoder over a folder of images with one network per worker thread.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "cnn/model_spec.h"
#include "io/image_decode.h"
#include "pipeline/place_encoder.h"

namespace vpr {

struct TraverseOptions {
  int threads = 0;             // worker threads, each with its own network; 0 = number of cores
  uint64_t max_pixels = kDefaultMaxPixels;  // images with more pixels (width x height) are refused undecoded
  bool show_progress = true;   // progress line on stderr
  std::string label = "images";
};

// Calls `per_image(index, maps)` for every image, from worker threads (never twice for one index).
// Each worker loads its own copy of the network. Errors (unreadable image, forward failure) are
// rethrown on the calling thread, naming the image.
void ForEachFeatureMaps(const ModelSpec& spec, const std::string& blob, const std::vector<std::string>& images,
                        const TraverseOptions& options,
                        const std::function<void(size_t, const FeatureMaps&)>& per_image);

// Regional features of every image, concatenated in image order (for vocabulary training).
RegionalFeatureSet CollectRegionalFeatures(const ModelSpec& spec, const std::string& blob,
                                           const std::vector<std::string>& images, const RegionOptions& regions,
                                           const TraverseOptions& options);

// Descriptor of every image, in image order. `all_zero_count` (optional) counts empty descriptors;
// `signatures` (optional) receives every image's region signature, from the same regions.
std::vector<VladDescriptor> EncodeImages(const ModelSpec& spec, const std::string& blob,
                                         const std::vector<std::string>& images, const PlaceEncoder& encoder,
                                         const TraverseOptions& options, int* all_zero_count = nullptr,
                                         std::vector<RegionSignature>* signatures = nullptr);

}  // namespace vpr
