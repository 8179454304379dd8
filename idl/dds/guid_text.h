// How vpr names a DDS participant in logs, status and `vpr status`: its GUID prefix as Fast DDS
// prints it (12 bytes, two hex digits each, dot-separated: "01.0f.3c.9a.4b.00.00.00.01.00.00.00").
#pragma once

#include <cstdio>
#include <fastdds/rtps/common/GuidPrefix_t.hpp>
#include <string>

namespace vpr::dds {

inline std::string GuidPrefixText(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) {
  std::string out;
  char byte[4];
  for (size_t i = 0; i < eprosima::fastrtps::rtps::GuidPrefix_t::size; ++i) {
    std::snprintf(byte, sizeof byte, i == 0 ? "%02x" : ".%02x", static_cast<unsigned>(prefix.value[i]));
    out += byte;
  }
  return out;
}

}  // namespace vpr::dds
