// What a reference keeps of its regions so a query's regions can be compared with them after the
// VLAD search (spatial re-ranking, docs/results.md): each kept region's bounding box and a short
// fixed-size code of its regional feature. The container is fixed here (it travels on the wire and
// in the database files); what the code bytes mean is rerank/region_code.h's business.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace vpr {

// Largest region count and code size a signature may have (bounds for the wire and the files).
constexpr int kMaxSignatureRegions = 1024;
constexpr int kMaxRegionCodeBytes = 256;

// Layout: region i's box is boxes[4i .. 4i+3] = r0, r1, c0, c1 (half-open rows and columns in
// feature-map cells, as vpr::Region; maps larger than 255 cells are refused), and its code is
// codes[i*code_bytes .. (i+1)*code_bytes). Regions are in energy order, strongest first.
struct RegionSignature {
  int count = 0;       // regions, 0 .. kMaxSignatureRegions (0: none kept, re-ranking unavailable)
  int code_bytes = 0;  // bytes of one region's code, 0 .. kMaxRegionCodeBytes
  std::vector<uint8_t> boxes;  // count x 4
  std::vector<uint8_t> codes;  // count x code_bytes

  bool empty() const { return count == 0; }
  size_t bytes() const { return boxes.size() + codes.size(); }
  // Throws vpr::Error with the reason when the sizes above do not hold or a box is empty or inverted.
  void Validate() const;
};

bool operator==(const RegionSignature& a, const RegionSignature& b);

}  // namespace vpr
