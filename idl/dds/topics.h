// Topic names of the vpr services, in one place. Images use ROS 2's names ("rt/" + the ROS topic),
// so a ROS 2 camera driver feeds the extractor with no bridge; the vpr topics use the same "rt/"
// convention so ROS 2 tools list them too. QoS of each: dds/qos.h (docs/dds.md says why).
#pragma once

#include <string>

namespace vpr::dds {

// Extractor -> matcher: descriptors to enrol or to answer (vpr::msg::Descriptor).
inline const std::string kDescriptorTopic = "rt/vpr/descriptors";
// Matcher -> clients: enrolment acks, query answers, errors (vpr::msg::Answer), correlated by
// (client_id, sequence_number) of the request.
inline const std::string kAnswerTopic = "rt/vpr/answers";
// Operator -> matcher: "save", "ping" (vpr::msg::Command), answered on kAnswerTopic.
inline const std::string kCommandTopic = "rt/vpr/commands";
// Matcher -> anyone: periodic status (vpr::msg::MatcherStatus), latest kept for late joiners.
inline const std::string kStatusTopic = "rt/vpr/matcher_status";

// ROS 2 camera topics: ROS topic "/<camera>/image_raw" is DDS topic "rt/<camera>/image_raw".
inline std::string ImageTopic(const std::string& camera) { return "rt/" + camera + "/image_raw"; }
inline std::string CompressedImageTopic(const std::string& camera) {
  return "rt/" + camera + "/image_raw/compressed";
}

}  // namespace vpr::dds
