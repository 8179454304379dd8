// Wire adapter for the extractor's output: a frame's PlaceEncoding (descriptor and region
// signature) to a vpr_msgs::msg::Descriptor (built by the client library's one builder,
// matcher/client/request_wire.h). The extractor sends them through one MatcherClient
// (extractor/delivery_window.h), which stamps the client id and sequence number the matcher echoes
// in its Answer.
#pragma once

#include <cstdint>
#include <string>

#include "Descriptor.h"
#include "extractor/extractor_options.h"
#include "query_answer.h"
#include "request_wire.h"
#include "pipeline/place_encoder.h"

namespace vpr::extractor {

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
client::ReferenceFields FieldsOf(const FrameInfo& info);

// How enrolments are made idempotent (docs/dds.md, "Extractor: acknowledgement and retries").
struct EnrolmentKeys {
  // Empty: the key is source + frame (DefaultReferenceKey), so a re-run of the same input is
  // answered with the ids already stored. Else (--allow-duplicates) the key is prefixed with this
  // run's id: frames stored by earlier runs are stored again, a re-send inside this run is not.
  std::string run_prefix;
};

// The idempotency key of a frame's enrolment.
std::string EnrolmentKey(const FrameInfo& info, const EnrolmentKeys& keys);

// The wire message of one frame's descriptor and region signature: an ENROL (with its idempotency
// key) for a reference input, a QUERY with `query` for a query input; everything but client_id and
// sequence_number.
vpr_msgs::msg::Descriptor FrameMessage(const FrameInfo& info, const PlaceEncoding& encoding,
                                       const std::string& vocabulary_id, const client::QueryOptions& query,
                                       const EnrolmentKeys& keys = {});

// The prefix of the extractor's client id: "vpr-extractor-<host>-<pid>-<random>".
inline constexpr const char* kExtractorClientIdPrefix = "vpr-extractor-";

}  // namespace vpr::extractor
