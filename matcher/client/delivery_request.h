// What a confirmed sender (vpr-extractor, `vpr enrol`) knows of each request it hands to the
// delivery window (delivery_window.h): the frame it came from, its role, and how an enrolment is made
// idempotent. Shared by both senders, so that they confirm, retry and report alike.
#pragma once

#include <cstdint>
#include <string>

#include "request_wire.h"

namespace vpr::client {

// What a frame's request asks of the matcher.
enum class Role {
  kReference,  // enrol it (KIND_ENROL)
  kQuery,      // search for it (KIND_QUERY)
  kMap,        // search, then enrol, in one request (KIND_MAP: map while localising)
};
std::string ToString(Role role);  // "reference", "query", "map"

// What the wire needs to know about the frame a descriptor came from.
struct FrameInfo {
  std::string source;
  Role role = Role::kReference;
  int64_t frame = 0;
  int64_t stamp_ns = 0;
  std::string frame_id;  // the camera's header frame_id, the file name (folders), the video file name
  std::string metadata;
};

// The request fields of a frame: source, frame, stamp, frame_id, metadata.
ReferenceFields FieldsOf(const FrameInfo& info);

// How enrolments are made idempotent (docs/dds.md, "Extractor: acknowledgement and retries").
struct EnrolmentKeys {
  // Empty: the key is source + frame (DefaultReferenceKey), so a re-run of the same input is
  // answered with the ids already stored. Else (--allow-duplicates) the key is prefixed with this
  // run's id: frames stored by earlier runs are stored again, a re-send inside this run is not.
  std::string run_prefix;
};

// The idempotency key of a frame's enrolment ("" = the matcher's default, source + frame).
std::string EnrolmentKey(const FrameInfo& info, const EnrolmentKeys& keys);

}  // namespace vpr::client
