#include "extractor/frame_message.h"

namespace vpr::extractor {

vpr_msgs::msg::Descriptor FrameMessage(const FrameInfo& info, const PlaceEncoding& encoding,
                                       const std::string& vocabulary_id, const client::QueryOptions& query,
                                       const EnrolmentKeys& keys, bool enrol_new_only) {
  client::ReferenceFields fields = FieldsOf(info);
  fields.regions = encoding.signature;  // enrolments store it, queries are re-ranked with it
  if (info.role == Role::kQuery) return client::QueryMessage(encoding.descriptor, vocabulary_id, query, fields);
  fields.idempotency_key = EnrolmentKey(info, keys);  // a map request's enrolment is idempotent too
  if (info.role == Role::kMap)
    return client::MapMessage(encoding.descriptor, vocabulary_id, query, fields, enrol_new_only);
  return client::EnrolmentMessage(encoding.descriptor, vocabulary_id, fields);
}

}  // namespace vpr::extractor
