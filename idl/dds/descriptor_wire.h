// Conversion between the library's VladDescriptor and the wire's vpr::msg::Descriptor.
#pragma once

#include "Descriptor.h"
#include "vlad/vlad_descriptor.h"

namespace vpr::dds {

// Copies shape, words and values into `msg` (other fields untouched).
void ToWire(const VladDescriptor& descriptor, vpr::msg::Descriptor& msg);
// Validates (V, K > 0; sorted in-range unique words; values = words * K; finite) and throws
// vpr::Error with the reason on a malformed message.
VladDescriptor FromWire(const vpr::msg::Descriptor& msg);

}  // namespace vpr::dds
