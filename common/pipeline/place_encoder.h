// From feature maps to a place descriptor: regions -> regional features -> VLAD. The single-image API
// the services use; traverse_encoder.h runs it over a folder.
#pragma once

#include <vector>

#include "cnn/feature_maps.h"
#include "regions/region_detector.h"
#include "rerank/region_code.h"
#include "rerank/region_signature.h"
#include "vlad/vlad_descriptor.h"
#include "vlad/vlad_encoder.h"
#include "vlad/vocabulary.h"

namespace vpr {

// An image's regional features: n rows of K floats (row-major), one per kept region.
struct RegionalFeatureSet {
  int n = 0;
  int K = 0;
  std::vector<float> data;
};

// Regions + their box-sum features for one image (no vocabulary needed: this is what trains one).
RegionalFeatureSet ComputeRegionalFeatures(const FeatureMaps& maps, const RegionOptions& options);

// An image's place descriptor and the region signature for re-ranking it (rerank/region_code.h),
// both from the same regions.
struct PlaceEncoding {
  VladDescriptor descriptor;
  RegionSignature signature;
};

// Immutable; Encode is safe to call from several threads at once.
class PlaceEncoder {
 public:
  // The region options must be those the vocabulary was learned with (checked by the caller through
  // Vocabulary::CheckCompatible, which also compares model and blob).
  PlaceEncoder(const Vocabulary& vocabulary, RegionOptions regions, VladOptions vlad);

  // `all_zero` (optional) reports a descriptor with no energy (e.g. an all-background image).
  VladDescriptor Encode(const FeatureMaps& maps, bool* all_zero = nullptr) const;
  // The descriptor and the region signature from one region pass (what references and queries
  // carry for spatial re-ranking).
  PlaceEncoding EncodeWithSignature(const FeatureMaps& maps, bool* all_zero = nullptr) const;

  const Vocabulary& vocabulary() const { return vocabulary_; }
  const RegionOptions& region_options() const { return regions_; }
  const VladOptions& vlad_options() const { return vlad_; }

 private:
  const Vocabulary& vocabulary_;
  RegionOptions regions_;
  VladOptions vlad_;
  RegionCoder coder_;
};

}  // namespace vpr
