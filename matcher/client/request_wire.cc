#include "request_wire.h"

#include "dds/descriptor_wire.h"
#include "dds/wire_time.h"
#include "dds/wire_version.h"
#include "util/check.h"

namespace vpr::client {

vpr_msgs::msg::Descriptor DescriptorMessage(uint8_t kind, const VladDescriptor& descriptor,
                                            const std::string& vocabulary_id, const ReferenceFields& fields,
                                            const QueryOptions& options) {
  VPR_CHECK(!vocabulary_id.empty(), "the client has no vocabulary id (ClientOptions::vocabulary_id) to send");
  vpr_msgs::msg::Descriptor msg;
  msg.wire_version(dds::kWireVersion);
  msg.kind(kind);
  dds::ToWire(descriptor, msg);
  msg.vocabulary_id(vocabulary_id);
  msg.source(fields.source);
  msg.frame(fields.frame);
  msg.header().stamp(dds::ToTime(fields.stamp_ns));
  msg.header().frame_id(fields.frame_id);
  msg.metadata(fields.metadata);
  msg.regions(dds::ToWire(fields.regions));  // enrolments store it, queries are re-ranked with it
  const bool enrols = kind == vpr_msgs::msg::KIND_ENROL || kind == vpr_msgs::msg::KIND_MAP;
  const bool searches = kind == vpr_msgs::msg::KIND_QUERY || kind == vpr_msgs::msg::KIND_MAP;
  if (enrols) {
    msg.idempotency_key(fields.idempotency_key);
    msg.allow_duplicate(fields.allow_duplicate);
  }
  if (searches) {
    VPR_CHECK(options.k >= 0, "query: k must be >= 0 (0 = the matcher's default), got ", options.k);
    VPR_CHECK(options.exclude_recent_frames >= 0 && options.exclude_recent_ns >= 0,
              "query: the recent-frame and recent-age exclusions must be >= 0 (0 = off), got ",
              options.exclude_recent_frames, " frames and ", options.exclude_recent_ns, " ns");
    VPR_CHECK((options.exclude_recent_frames == 0 && options.exclude_recent_ns == 0) || !fields.source.empty(),
              "query: excluding the source's own recent frames needs the query's source");
    msg.top_k(static_cast<uint32_t>(options.k));
    msg.include_sources(options.include_sources);
    msg.exclude_sources(options.exclude_sources);
    msg.exclude_recent_frames(options.exclude_recent_frames);
    msg.exclude_recent_ns(options.exclude_recent_ns);
  }
  return msg;
}

vpr_msgs::msg::Descriptor EnrolmentMessage(const VladDescriptor& descriptor, const std::string& vocabulary_id,
                                           const ReferenceFields& fields) {
  return DescriptorMessage(vpr_msgs::msg::KIND_ENROL, descriptor, vocabulary_id, fields);
}

vpr_msgs::msg::Descriptor QueryMessage(const VladDescriptor& descriptor, const std::string& vocabulary_id,
                                       const QueryOptions& options, const ReferenceFields& fields) {
  return DescriptorMessage(vpr_msgs::msg::KIND_QUERY, descriptor, vocabulary_id, fields, options);
}

vpr_msgs::msg::Descriptor MapMessage(const VladDescriptor& descriptor, const std::string& vocabulary_id,
                                     const QueryOptions& options, const ReferenceFields& fields,
                                     bool enrol_new_only) {
  vpr_msgs::msg::Descriptor msg =
      DescriptorMessage(vpr_msgs::msg::KIND_MAP, descriptor, vocabulary_id, fields, options);
  msg.enrol_new_only(enrol_new_only);
  return msg;
}

vpr_msgs::msg::Descriptor PingMessage() {
  vpr_msgs::msg::Descriptor msg;
  msg.wire_version(dds::kWireVersion);
  msg.kind(vpr_msgs::msg::KIND_PING);
  return msg;
}

vpr_msgs::msg::Command CommandMessage(const std::string& command, const std::string& argument) {
  vpr_msgs::msg::Command msg;
  msg.wire_version(dds::kWireVersion);
  msg.command(command);
  msg.argument(argument);
  return msg;
}

}  // namespace vpr::client
