// Checks a serialized sample (CDR, as Fast DDS and every ROS 2 vendor write XCDR1 final types) against
// its type's layout (dds/wire_layout.h) before anything decodes it: every string and sequence within
// its bound and inside the payload, so the generated decoder (fastddsgen 2.3 checks no bound, and
// resizes a sequence of strings to whatever count the sample claims) never allocates beyond a bound.
// It also applies the version rule of docs/dds.md "Versions" to samples of other layouts.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "dds/wire_layout.h"

namespace vpr::dds {

struct CdrCheck {
  enum class Outcome {
    kWhole,    // every field of the layout present (and, from a newer writer, maybe more: ignored)
    kOlder,    // ends at a field boundary and the sample's wire_version is older: the rest takes defaults
    kRefused,  // over a bound, cut inside a field, or short without being older: undecodable
  };
  Outcome outcome = Outcome::kRefused;
  std::string reason;           // kRefused: why, naming the field ("field 'include_sources': 70 entries, over the bound of 64")
  uint32_t wire_version = 0;    // the sample's (its first field), 0 when it has none
  size_t fields = 0;            // top-level fields present and valid
  size_t valid_bytes = 0;       // bytes after the 4-byte encapsulation holding those fields
};

// `data`/`length`: the serialized payload, encapsulation header included (Fast DDS's
// SerializedPayload_t). `reader_version`: the wire_version this build reads (kWireVersion); a
// layout whose first field is not `wire_version` (the ROS 2 image types) is checked for bounds only.
CdrCheck CheckCdr(const WireStruct& layout, const uint8_t* data, size_t length, uint32_t reader_version);

}  // namespace vpr::dds
