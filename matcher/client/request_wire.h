// Library requests -> the wire's vpr::msg::Descriptor and vpr::msg::Command (the client's outgoing
// direction). client_id and sequence_number are set by MatcherClient when it sends.
#pragma once

#include <cstdint>
#include <string>

#include "Command.h"
#include "Descriptor.h"
#include "query_answer.h"
#include "vlad/vlad_descriptor.h"

namespace vpr::client {

// What is enrolled with a reference besides its descriptor.
struct ReferenceFields {
  std::string source;    // robot / camera id
  int64_t frame = 0;     // frame sequence within the source
  int64_t stamp_ns = 0;  // capture time, ns since the epoch
  std::string metadata;  // free form (e.g. a pose as JSON), returned with every match
};

// A REFERENCE descriptor.
vpr::msg::Descriptor EnrolmentMessage(const VladDescriptor& descriptor, const std::string& vocabulary_id,
                                      const ReferenceFields& fields);

// A QUERY descriptor; `fields` (optional) name the query in the matcher's log lines.
vpr::msg::Descriptor QueryMessage(const VladDescriptor& descriptor, const std::string& vocabulary_id,
                                  const QueryOptions& options, const ReferenceFields& fields = {});

vpr::msg::Command CommandMessage(const std::string& command, const std::string& argument);

// builtin_interfaces/Time of ns since the epoch (floor division, so nanosec is in [0, 1e9)).
void SetStamp(vpr::msg::Descriptor& msg, int64_t stamp_ns);

}  // namespace vpr::client
