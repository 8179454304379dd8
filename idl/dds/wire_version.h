// The version of the vpr_msgs layout this build speaks (docs/dds.md, "Versions"). Every vpr message
// starts with `uint32 wire_version`; a compatible change appends fields at the end of a message and
// raises this number, a breaking one moves the topics to rt/vpr/v<N>/ (idl/dds/topics.h).
#pragma once

#include <cstdint>

namespace vpr::dds {

constexpr uint32_t kWireVersion = 1;

}  // namespace vpr::dds
