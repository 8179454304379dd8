#include "rerank/region_signature.h"

#include "util/check.h"

namespace vpr {

void RegionSignature::Validate() const {
  VPR_CHECK(count >= 0 && count <= kMaxSignatureRegions, "region signature: ", count, " regions, at most ",
            kMaxSignatureRegions, " allowed");
  VPR_CHECK(code_bytes >= 0 && code_bytes <= kMaxRegionCodeBytes, "region signature: codes of ", code_bytes,
            " bytes, at most ", kMaxRegionCodeBytes, " allowed");
  VPR_CHECK(boxes.size() == static_cast<size_t>(count) * 4, "region signature: ", boxes.size(), " box bytes for ",
            count, " regions (4 per region expected)");
  VPR_CHECK(codes.size() == static_cast<size_t>(count) * static_cast<size_t>(code_bytes), "region signature: ",
            codes.size(), " code bytes for ", count, " regions of ", code_bytes, " bytes");
  for (int i = 0; i < count; ++i) {
    const uint8_t* b = &boxes[static_cast<size_t>(i) * 4];
    VPR_CHECK(b[0] < b[1] && b[2] < b[3], "region signature: region ", i, " has an empty box (rows ", int{b[0]},
              "..", int{b[1]}, ", columns ", int{b[2]}, "..", int{b[3]}, ")");
  }
}

bool operator==(const RegionSignature& a, const RegionSignature& b) {
  return a.count == b.count && a.code_bytes == b.code_bytes && a.boxes == b.boxes && a.codes == b.codes;
}

}  // namespace vpr
