// Wire adapter for the extractor's output: a frame's PlaceEncoding (descriptor and region
// signature) to a vpr_msgs::msg::Descriptor (built by the client library's one builder,
// matcher/client/request_wire.h). The extractor sends them through one MatcherClient
// (matcher/client/delivery_window.h), which stamps the client id and sequence number the matcher echoes
// in its Answer.
#pragma once

#include <cstdint>
#include <string>

#include "Descriptor.h"
#include "delivery_request.h"
#include "extractor/extractor_options.h"
#include "query_answer.h"
#include "request_wire.h"
#include "pipeline/place_encoder.h"

namespace vpr::extractor {

// The frame's identity and role, and the enrolment keys: shared with `vpr enrol` through the client
// library (matcher/client/delivery_request.h).
using client::EnrolmentKey;
using client::EnrolmentKeys;
using client::FieldsOf;
using client::FrameInfo;

// The wire message of one frame's descriptor and region signature: an ENROL (with its idempotency
// key) for a reference input, a QUERY with `query` for a query input, a MAP (both, and
// `enrol_new_only`) for a map input; everything but client_id and sequence_number.
vpr_msgs::msg::Descriptor FrameMessage(const FrameInfo& info, const PlaceEncoding& encoding,
                                       const std::string& vocabulary_id, const client::QueryOptions& query,
                                       const EnrolmentKeys& keys = {}, bool enrol_new_only = false);

// The prefix of the extractor's client id: "vpr-extractor-<host>-<pid>-<random>".
inline constexpr const char* kExtractorClientIdPrefix = "vpr-extractor-";

}  // namespace vpr::extractor
