// Library requests -> the wire's vpr_msgs::msg::Descriptor and vpr_msgs::msg::Command: the one place
// where descriptor messages are built, for the client library's requests and the extractor's
// (extractor/frame_message.h). client_id and sequence_number are set when the message is sent.
// Bounds are not checked here: the writer refuses a sample over one (dds/decode_guard.h), naming the
// field (LastWriteRefusal), and the sender reports that.
#pragma once

#include <cstdint>
#include <string>

#include "Command.h"
#include "Descriptor.h"
#include "query_answer.h"
#include "rerank/region_signature.h"
#include "vlad/vlad_descriptor.h"

namespace vpr::client {

// What a request says of the image it was made from (and, for an enrolment, what is stored with it).
struct ReferenceFields {
  std::string source;        // robot / camera id
  int64_t frame = 0;         // frame number within the source
  int64_t stamp_ns = 0;      // capture time, ns since the epoch (the header stamp)
  std::string metadata;      // free form (e.g. a pose as JSON), returned with every match
  // (The members below are initialised in-class so that the common {source, frame, stamp, metadata}
  // initialisers need not name them.)
  std::string frame_id{};    // the image's ROS frame_id (camera frame), or its file name for folders
  RegionSignature regions{};  // for spatial re-ranking; empty = none
  // Enrolment: the key a retry is recognised by (empty = source + frame), and whether to store the
  // request even when its key already is (docs/dds.md, "Idempotent enrolment").
  std::string idempotency_key{};
  bool allow_duplicate = false;
};

// A descriptor message of `kind` (vpr_msgs::msg::KIND_*): wire version, kind, the descriptor, the
// vocabulary id, the identity and enrolment fields of `fields`, and for QUERY and MAP the query
// options (checked: k >= 0, exclusions >= 0 and only with a source). Throws vpr::Error otherwise.
vpr_msgs::msg::Descriptor DescriptorMessage(uint8_t kind, const VladDescriptor& descriptor,
                                            const std::string& vocabulary_id, const ReferenceFields& fields,
                                            const QueryOptions& options = {});

// An ENROL descriptor.
vpr_msgs::msg::Descriptor EnrolmentMessage(const VladDescriptor& descriptor, const std::string& vocabulary_id,
                                           const ReferenceFields& fields);

// A QUERY descriptor; `fields` name the query (its identity comes back in the answer; the
// recent-frame exclusions count from its frame and stamp).
vpr_msgs::msg::Descriptor QueryMessage(const VladDescriptor& descriptor, const std::string& vocabulary_id,
                                       const QueryOptions& options, const ReferenceFields& fields = {});

// A MAP descriptor: searched as a query, then enrolled (unless `enrol_new_only` and the place is known).
vpr_msgs::msg::Descriptor MapMessage(const VladDescriptor& descriptor, const std::string& vocabulary_id,
                                     const QueryOptions& options, const ReferenceFields& fields,
                                     bool enrol_new_only);

// The handshake's descriptor (KIND_PING), for the enrolments or queries topic.
vpr_msgs::msg::Descriptor PingMessage();

vpr_msgs::msg::Command CommandMessage(const std::string& command, const std::string& argument);

}  // namespace vpr::client
