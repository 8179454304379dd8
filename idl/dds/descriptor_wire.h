// Conversion between the library's VladDescriptor / RegionSignature and the wire's vpr_msgs types.
#pragma once

#include "Descriptor.h"
#include "rerank/region_signature.h"
#include "vlad/vlad_descriptor.h"

namespace vpr::dds {

// Copies shape, words and values into `msg` (other fields untouched).
void ToWire(const VladDescriptor& descriptor, vpr_msgs::msg::Descriptor& msg);
// Validates (V, K > 0; sorted in-range unique words; values = words * K; finite) and throws
// vpr::Error with the reason on a malformed message.
VladDescriptor FromWire(const vpr_msgs::msg::Descriptor& msg);

// Region signatures travel as they are stored (region_signature.h's layout).
vpr_msgs::msg::RegionSignature ToWire(const RegionSignature& signature);
// Throws vpr::Error (RegionSignature::Validate's reason) on a malformed one.
RegionSignature FromWire(const vpr_msgs::msg::RegionSignature& msg);

}  // namespace vpr::dds
