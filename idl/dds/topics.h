// Topic names of the vpr services, in one place (docs/dds.md, "Topics"). ROS 2 topic /[NS/]vpr/X is
// DDS topic rt/[NS/]vpr/X, so ROS 2 tools list and echo them (type names: vpr_msgs/msg/*). One topic
// per right (docs/dds.md): who may change the map writes `enrolments`, who may ask where it is
// `queries`, who may administer `commands`. QoS of each: dds/qos.h.
#pragma once

#include <string>

namespace vpr::dds {

struct TopicNames {
  std::string enrolments;        // Descriptor (ENROL, MAP, PING): mapper -> matcher
  std::string queries;           // Descriptor (QUERY, PING): mapper, localiser -> matcher
  std::string commands;          // Command (save, remove, remove_source, ping): admin -> matcher
  std::string answers;           // Answer: matcher -> every client
  std::string matcher_status;    // MatcherStatus: matcher -> anyone
  std::string extractor_status;  // ExtractorStatus: extractor -> anyone
};

// The topics under ROS 2 namespace `ns` ("" = none: rt/vpr/...; "robot1" or "/fleet/robot1/" =
// rt/robot1/vpr/..., rt/fleet/robot1/vpr/...): a leading and a trailing slash are dropped, the rest
// must follow ROS 2's name rules (tokens of letters, digits and '_' separated by single '/', none
// starting with a digit, at most 200 bytes). Throws vpr::Error naming the namespace and the rule.
TopicNames Topics(const std::string& ns = "");

// Throws as Topics does when `ns` is not a valid namespace.
void CheckNamespace(const std::string& ns);

// ROS 2 topic `topic` as its DDS topic: "/zed/left/image_rect_color" (or without the leading slash:
// vpr runs in no node namespace, so a relative name is absolute) -> "rt/zed/left/image_rect_color".
// ROS 2's name rules as for namespaces, and no trailing '/' (at most 230 bytes). Throws vpr::Error
// naming the topic and the rule.
std::string RosTopic(const std::string& topic);
// The same name as ROS 2 tools print it, without the leading slash: "zed/left/image_rect_color".
std::string RosName(const std::string& topic);

// ROS 2 camera topics (image_transport's names): camera "front" or "/front" publishes ROS topic
// "/front/image_raw" = DDS topic "rt/front/image_raw", and its compressed transport
// "rt/front/image_raw/compressed". Throw as RosTopic.
std::string ImageTopic(const std::string& camera);
std::string CompressedImageTopic(const std::string& camera);

}  // namespace vpr::dds
