// builtin_interfaces/Time <-> nanoseconds since the epoch, the one conversion every wire adapter uses.
#pragma once

#include <cstdint>

#include "builtin_interfaces/msg/Time.h"

namespace vpr::dds {

// Floor division, so nanosec is in [0, 1e9) for stamps before the epoch too.
inline builtin_interfaces::msg::Time ToTime(int64_t ns) {
  int64_t sec = ns / 1000000000, nsec = ns % 1000000000;
  if (nsec < 0) {
    nsec += 1000000000;
    --sec;
  }
  builtin_interfaces::msg::Time t;
  t.sec(static_cast<int32_t>(sec));
  t.nanosec(static_cast<uint32_t>(nsec));
  return t;
}

inline int64_t Nanoseconds(const builtin_interfaces::msg::Time& t) {
  return static_cast<int64_t>(t.sec()) * 1000000000 + static_cast<int64_t>(t.nanosec());
}

}  // namespace vpr::dds
