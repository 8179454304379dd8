#include "delivery_request.h"

#include "db/reference_database.h"

namespace vpr::client {

std::string ToString(Role role) {
  switch (role) {
    case Role::kReference: return "reference";
    case Role::kQuery: return "query";
    case Role::kMap: return "map";
  }
  return "?";
}

ReferenceFields FieldsOf(const FrameInfo& info) {
  ReferenceFields f;
  f.source = info.source;
  f.frame = info.frame;
  f.stamp_ns = info.stamp_ns;
  f.frame_id = info.frame_id;
  f.metadata = info.metadata;
  return f;
}

std::string EnrolmentKey(const FrameInfo& info, const EnrolmentKeys& keys) {
  // Empty on the wire is the matcher's own default key (source + frame), within the wire's bound
  // whatever the source's length.
  if (keys.run_prefix.empty()) return "";
  return keys.run_prefix + '\n' + DefaultReferenceKey(info.source, info.frame);
}

}  // namespace vpr::client
