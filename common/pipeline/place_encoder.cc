#include "pipeline/place_encoder.h"

#include "util/check.h"

namespace vpr {

RegionalFeatureSet ComputeRegionalFeatures(const FeatureMaps& maps, const RegionOptions& options) {
  const std::vector<Region> regions = DetectRegions(maps, options);
  RegionalFeatureSet set;
  set.n = static_cast<int>(regions.size());
  set.K = maps.K;
  set.data = RegionalFeatures(maps, regions);
  return set;
}

PlaceEncoder::PlaceEncoder(const Vocabulary& vocabulary, RegionOptions regions, VladOptions vlad)
    : vocabulary_(vocabulary), regions_(regions), vlad_(vlad), coder_(vocabulary.K()) {
  regions_.Check();
  vlad_.Check();
}

VladDescriptor PlaceEncoder::Encode(const FeatureMaps& maps, bool* all_zero) const {
  VPR_CHECK(maps.K == vocabulary_.K(), "encode: feature maps have K=", maps.K, " but vocabulary ", vocabulary_.id(),
            " has K=", vocabulary_.K());
  const RegionalFeatureSet f = ComputeRegionalFeatures(maps, regions_);
  return EncodeVlad(vocabulary_, f.data.data(), f.n, vlad_, all_zero);
}

PlaceEncoding PlaceEncoder::EncodeWithSignature(const FeatureMaps& maps, bool* all_zero) const {
  VPR_CHECK(maps.K == vocabulary_.K(), "encode: feature maps have K=", maps.K, " but vocabulary ", vocabulary_.id(),
            " has K=", vocabulary_.K());
  const std::vector<Region> regions = DetectRegions(maps, regions_);
  const std::vector<float> features = RegionalFeatures(maps, regions);
  PlaceEncoding out;
  out.descriptor = EncodeVlad(vocabulary_, features.data(), static_cast<int>(regions.size()), vlad_, all_zero);
  out.signature = coder_.Encode(features.data(), regions);
  return out;
}

}  // namespace vpr
