#include "extractor/frame_message.h"

#include "db/reference_database.h"

namespace vpr::extractor {

client::ReferenceFields FieldsOf(const FrameInfo& info) {
  client::ReferenceFields f;
  f.source = info.source;
  f.frame = info.frame;
  f.stamp_ns = info.stamp_ns;
  f.frame_id = info.frame_id;
  f.metadata = info.metadata;
  return f;
}

std::string EnrolmentKey(const FrameInfo& info, const EnrolmentKeys& keys) {
  // Empty on the wire is the matcher's own default key (source + frame), within the wire's bound
  // whatever the source's length.
  if (keys.run_prefix.empty()) return "";
  return keys.run_prefix + '\n' + DefaultReferenceKey(info.source, info.frame);
}

vpr_msgs::msg::Descriptor FrameMessage(const FrameInfo& info, const PlaceEncoding& encoding,
                                       const std::string& vocabulary_id, const client::QueryOptions& query,
                                       const EnrolmentKeys& keys) {
  client::ReferenceFields fields = FieldsOf(info);
  fields.regions = encoding.signature;  // enrolments store it, queries are re-ranked with it
  if (info.role == Role::kQuery) return client::QueryMessage(encoding.descriptor, vocabulary_id, query, fields);
  fields.idempotency_key = EnrolmentKey(info, keys);
  return client::EnrolmentMessage(encoding.descriptor, vocabulary_id, fields);
}

}  // namespace vpr::extractor
