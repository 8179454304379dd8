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

// Most matches one query may ask for (top_k): the wire's bound on an Answer's matches.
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

// Whether the request searches (QUERY, MAP) / adds a reference (ENROL, MAP).
bool Searches(const vpr_msgs::msg::Descriptor& msg);
bool Enrols(const vpr_msgs::msg::Descriptor& msg);

// Checks, in this order: the sample was decoded whole (dds/decode_guard.h), its kind (ENROL, QUERY or
// MAP; a PING is answered before any check), vocabulary id, V and K, word count, value count, word
// ids (in [0, V), strictly ascending, hence unique), finite values, the string bounds of the wire
// (source, frame_id, metadata, key), the region signature, and for searches top_k <=
// kMaxTopK and the loop-closure exclusions.
RequestStatus ValidateDescriptor(const vpr_msgs::msg::Descriptor& msg, const VocabularyIdentity& vocabulary);

// The descriptor of a message ValidateDescriptor accepted; words and values are moved out of `msg`.
VladDescriptor TakeDescriptor(vpr_msgs::msg::Descriptor& msg);

// What an enrolment says of itself: source, frame, stamp, frame_id, idempotency key, metadata and
// region signature (the id is the database's). Throws vpr::Error on a malformed region signature
// (which ValidateDescriptor refuses first).
ReferenceInfo ReferenceInfoOf(const vpr_msgs::msg::Descriptor& msg);

// The idempotency key the request is stored under: its own, or DefaultReferenceKey(source, frame).
std::string EffectiveKeyOf(const vpr_msgs::msg::Descriptor& msg);

// Capture time of the message in ns since the epoch (its header's builtin_interfaces/Time).
int64_t StampNs(const vpr_msgs::msg::Descriptor& msg);

// "source 'cam0' frame 12 from client 'host-1-ab' (sequence 3)": how log lines name a request.
std::string DescribeRequest(const vpr_msgs::msg::Descriptor& msg);

}  // namespace vpr::matcher
