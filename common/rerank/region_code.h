// The region code of a region signature (rerank/region_signature.h): what a reference keeps of each
// regional feature so that a query's regions can be matched to it after the VLAD search.
//
// Code: the regional feature f (K box-summed activations, >= 0 after the network's ReLU) is
// Hellinger-normalised, h = sqrt(f / sum f) (unit L2 norm; the dot product of two is the Bhattacharyya
// coefficient of the two activation distributions), projected by a fixed K x 512 matrix drawn from a
// seeded generator, and reduced to the 512 signs of the projection (sign random projection, Charikar
// 2002): the Hamming distance of two codes estimates the angle between the two h. 64 bytes a region,
// no training data at all (the matrix depends only on K and the seed), bit-exact on every machine
// but for projections that round to within float precision of 0.
//
// Regions of one image that share a bounding box have the same box-sum feature (features depend on
// the box only), so a signature keeps each distinct box once, in energy order of its first region.
#pragma once

#include <cstdint>
#include <vector>

#include "regions/region.h"
#include "rerank/region_signature.h"

namespace vpr {

constexpr int kRegionCodeBits = 512;
constexpr int kRegionCodeBytes = kRegionCodeBits / 8;
// Seed of the projection matrix; part of the code's definition (changing it makes codes incomparable).
constexpr uint64_t kRegionCodeSeed = 0x5245524e4b303031ULL;
// Names the code in descriptor files, so files with another code are refused rather than compared.
constexpr const char* kRegionCodeName = "hellinger-sign512-v1";

// Immutable after construction; Encode is safe to call from several threads at once.
class RegionCoder {
 public:
  // K: feature dimension (the feature maps' channel count). Another seed gives another, incomparable
  // code (for studies of the projection's effect; signatures always use kRegionCodeSeed).
  explicit RegionCoder(int K, uint64_t seed = kRegionCodeSeed);

  int K() const { return K_; }

  // The signature of an image's regions: `features` is regions.size() x K (row-major, row i of
  // regions[i], as RegionalFeatures returns), `regions` in energy order. Distinct boxes only (see
  // above), at most kMaxSignatureRegions. Empty (re-ranking unavailable) when a box reaches beyond
  // 255 cells (boxes are stored as bytes). Throws on an empty box or a non-finite feature.
  RegionSignature Encode(const float* features, const std::vector<Region>& regions) const;

  // The code of one feature (K floats) into `code` (kRegionCodeBytes bytes): bit b (byte b / 8, bit
  // b % 8, least significant first) is set when projection b of the Hellinger vector is >= 0.
  void EncodeOne(const float* feature, uint8_t* code) const;

 private:
  // Codes of the features rows[0], rows[1], ... of `features` (rows of K) into codes (one per row).
  void Project(const float* features, const std::vector<int>& rows, uint8_t* codes) const;

  int K_ = 0;
  std::vector<float> projection_;  // kRegionCodeBits x K, row-major
};

// Hamming distance of two codes of kRegionCodeBytes bytes (0 .. kRegionCodeBits).
int CodeDistance(const uint8_t* a, const uint8_t* b);

}  // namespace vpr
