// The matcher's checks on an incoming Descriptor, before anything touches the database. A malformed
// sample is a normal, counted event (a Status value, not an exception): the matcher answers it with
// ANSWER_ERROR and the reason, and goes on.
#pragma once

#include <cstdint>
#include <string>

#include "Descriptor.h"
#include "db/reference_database.h"
#include "vlad/vlad_descriptor.h"

namespace vpr::matcher {

// The vocabulary a matcher serves: every descriptor must carry exactly these.
struct VocabularyIdentity {
  std::string id;  // Vocabulary::id()
  int V = 0;
  int K = 0;
};

// Most matches one query may ask for (top_k); more is almost certainly a client bug.
constexpr uint32_t kMaxTopK = 1000;

// Outcome of a check: ok, or the reason a user can act on.
struct RequestStatus {
  std::string reason;  // empty when ok
  std::string kind;    // the reason's group as a metrics label ("vocabulary", "shape", ...); empty when ok
  bool ok() const { return reason.empty(); }
  static RequestStatus Ok() { return {}; }
  static RequestStatus Refused(std::string why, std::string kind = "other") {
    RequestStatus status;
    status.reason = std::move(why);
    status.kind = std::move(kind);
    return status;
  }
};

// Checks, in this order: the sample was decoded whole (client/decode_guard.h), role (REFERENCE or
// QUERY), vocabulary id, V and K, word count, value count,
// word ids (in [0, V), strictly ascending, hence unique), finite values, then the fields the
// database bounds (source, metadata lengths) and, for queries, top_k <= kMaxTopK.
RequestStatus ValidateDescriptor(const vpr::msg::Descriptor& msg, const VocabularyIdentity& vocabulary);

// The descriptor of a message ValidateDescriptor accepted; words and values are moved out of `msg`.
VladDescriptor TakeDescriptor(vpr::msg::Descriptor& msg);

// What a reference descriptor says of itself: source, frame, stamp, metadata (the id is the database's).
ReferenceInfo ReferenceInfoOf(const vpr::msg::Descriptor& msg);

// Capture time of the message in ns since the epoch (builtin_interfaces/Time: sec + nanosec).
int64_t StampNs(const vpr::msg::Descriptor& msg);

// "source 'cam0' frame 12 from client 'host-1-ab' (sequence 3)": how log lines name a request.
std::string DescribeRequest(const vpr::msg::Descriptor& msg);

}  // namespace vpr::matcher
