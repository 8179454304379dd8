#include "request_wire.h"

#include "dds/descriptor_wire.h"
#include "util/check.h"

namespace vpr::client {

void SetStamp(vpr::msg::Descriptor& msg, int64_t stamp_ns) {
  int64_t sec = stamp_ns / 1000000000;
  int64_t nsec = stamp_ns % 1000000000;
  if (nsec < 0) {
    nsec += 1000000000;
    --sec;
  }
  msg.stamp().sec(static_cast<int32_t>(sec));
  msg.stamp().nanosec(static_cast<uint32_t>(nsec));
}

namespace {
vpr::msg::Descriptor Base(const VladDescriptor& descriptor, const std::string& vocabulary_id,
                          const ReferenceFields& fields, uint8_t role) {
  VPR_CHECK(!vocabulary_id.empty(), "the client has no vocabulary id (ClientOptions::vocabulary_id) to send");
  vpr::msg::Descriptor msg;
  vpr::dds::ToWire(descriptor, msg);
  msg.vocabulary_id(vocabulary_id);
  msg.role(role);
  msg.source(fields.source);
  msg.frame(fields.frame);
  SetStamp(msg, fields.stamp_ns);
  msg.metadata(fields.metadata);
  return msg;
}
}  // namespace

vpr::msg::Descriptor EnrolmentMessage(const VladDescriptor& descriptor, const std::string& vocabulary_id,
                                      const ReferenceFields& fields) {
  return Base(descriptor, vocabulary_id, fields, vpr::msg::ROLE_REFERENCE);
}

vpr::msg::Descriptor QueryMessage(const VladDescriptor& descriptor, const std::string& vocabulary_id,
                                  const QueryOptions& options, const ReferenceFields& fields) {
  VPR_CHECK(options.k >= 0, "query: k must be >= 0 (0 = the matcher's default), got ", options.k);
  vpr::msg::Descriptor msg = Base(descriptor, vocabulary_id, fields, vpr::msg::ROLE_QUERY);
  msg.top_k(static_cast<uint32_t>(options.k));
  msg.include_sources(options.include_sources);
  msg.exclude_sources(options.exclude_sources);
  VPR_CHECK(options.exclude_recent_frames >= 0 && options.exclude_recent_ns >= 0,
            "query: the recent-frame and recent-age exclusions must be >= 0 (0 = off), got ",
            options.exclude_recent_frames, " frames and ", options.exclude_recent_ns, " ns");
  VPR_CHECK((options.exclude_recent_frames == 0 && options.exclude_recent_ns == 0) || !fields.source.empty(),
            "query: excluding the source's own recent frames needs the query's source");
  msg.exclude_recent_frames(options.exclude_recent_frames);
  msg.exclude_recent_ns(options.exclude_recent_ns);
  return msg;
}

vpr::msg::Command CommandMessage(const std::string& command, const std::string& argument) {
  vpr::msg::Command msg;
  msg.command(command);
  msg.argument(argument);
  return msg;
}

}  // namespace vpr::client
