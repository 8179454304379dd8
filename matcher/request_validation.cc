#include "request_validation.h"

#include <cmath>
#include <sstream>

#include "db/reference_database.h"
#include "dds/decode_guard.h"
#include "dds/descriptor_wire.h"
#include "dds/wire_bounds.h"
#include "dds/wire_time.h"
#include "rerank/region_code.h"
#include "util/check.h"

namespace vpr::matcher {

namespace {

// `kind`: the reason's label in the metrics (matcher_metrics.h), one per group of checks.
template <typename... Args>
RequestStatus Refuse(const char* kind, const Args&... args) {
  std::ostringstream os;
  (os << ... << args);
  return RequestStatus::Refused(os.str(), kind);
}

// A string field over the wire's bound (dds/wire_bounds.h); the wire already refuses those, so this
// catches messages built in-process.
RequestStatus CheckLength(const char* field, const std::string& value, uint32_t bound) {
  if (value.size() <= bound) return RequestStatus::Ok();
  return Refuse("limit", field, " of ", value.size(), " bytes exceeds the limit of ", bound);
}

}  // namespace

bool Searches(const vpr_msgs::msg::Descriptor& msg) {
  return msg.kind() == vpr_msgs::msg::KIND_QUERY || msg.kind() == vpr_msgs::msg::KIND_MAP;
}

bool Enrols(const vpr_msgs::msg::Descriptor& msg) {
  return msg.kind() == vpr_msgs::msg::KIND_ENROL || msg.kind() == vpr_msgs::msg::KIND_MAP;
}

RequestStatus ValidateDescriptor(const vpr_msgs::msg::Descriptor& msg, const VocabularyIdentity& vocabulary) {
  if (dds::IsUndecodable(msg)) return Refuse("undecodable", "the sample could not be decoded: ", dds::UndecodableReason(msg));
  if (!Searches(msg) && !Enrols(msg))
    return Refuse("kind", "unknown kind ", static_cast<int>(msg.kind()), " (expected ", int{vpr_msgs::msg::KIND_ENROL},
                  " = enrol, ", int{vpr_msgs::msg::KIND_QUERY}, " = query, ", int{vpr_msgs::msg::KIND_MAP}, " = map, ",
                  int{vpr_msgs::msg::KIND_PING}, " = ping)");
  if (msg.vocabulary_id() != vocabulary.id)
    return Refuse("vocabulary", "descriptor made with vocabulary '", msg.vocabulary_id(), "' but this matcher serves vocabulary '",
                  vocabulary.id, "'; encode with the matcher's vocabulary file");
  if (msg.num_words() != static_cast<uint32_t>(vocabulary.V) || msg.dim() != static_cast<uint32_t>(vocabulary.K))
    return Refuse("shape", "descriptor shape V=", msg.num_words(), " K=", msg.dim(), " differs from the vocabulary's V=",
                  vocabulary.V, " K=", vocabulary.K);
  const auto& words = msg.words();
  const auto& values = msg.values();
  if (words.size() > static_cast<size_t>(vocabulary.V))
    return Refuse("malformed", words.size(), " word ids for a vocabulary of V=", vocabulary.V);
  const size_t expected_values = words.size() * static_cast<size_t>(vocabulary.K);
  if (values.size() != expected_values)
    return Refuse("malformed", values.size(), " values for ", words.size(), " words of K=", vocabulary.K, " (expected ",
                  expected_values, ")");
  for (size_t i = 0; i < words.size(); ++i) {
    if (words[i] < 0 || words[i] >= vocabulary.V)
      return Refuse("malformed", "word id ", words[i], " at position ", i, " out of range [0, ", vocabulary.V, ")");
    if (i > 0 && words[i - 1] == words[i]) return Refuse("malformed", "duplicate word id ", words[i], " at position ", i);
    if (i > 0 && words[i - 1] > words[i])
      return Refuse("malformed", "word ids not sorted ascending at position ", i, " (", words[i - 1], " then ", words[i], ")");
  }
  for (size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i])) return Refuse("malformed", "non-finite value ", values[i], " at index ", i);
  for (const RequestStatus& s : {CheckLength("source name", msg.source(), dds::kMaxSourceBytes),
                                 CheckLength("frame_id", msg.header().frame_id(), dds::kMaxFrameIdBytes),
                                 CheckLength("metadata", msg.metadata(), dds::kMaxMetadataBytes),
                                 CheckLength("idempotency key", msg.idempotency_key(), dds::kMaxIdempotencyKeyBytes)})
    if (!s.ok()) return s;
  {  // enrolments store it, queries are re-ranked with it
    try {
      dds::FromWire(msg.regions());
    } catch (const Error& e) {
      return Refuse("malformed", e.what());
    }
    // Stored codes of another size would make every later query's re-ranking fail.
    if (msg.regions().count() > 0 && msg.regions().code_bytes() != kRegionCodeBytes)
      return Refuse("malformed", "region signature: codes of ", msg.regions().code_bytes(),
                    " bytes; this matcher compares ", kRegionCodeName, " codes of ", kRegionCodeBytes, " bytes");
  }
  if (Searches(msg)) {
    if (msg.top_k() > kMaxTopK) return Refuse("limit", "top_k ", msg.top_k(), " exceeds the limit of ", kMaxTopK);
    if (msg.exclude_recent_frames() < 0)
      return Refuse("query_options", "exclude_recent_frames ", msg.exclude_recent_frames(), " is negative (0 = off)");
    if (msg.exclude_recent_ns() < 0)
      return Refuse("query_options", "exclude_recent_ns ", msg.exclude_recent_ns(), " is negative (0 = off)");
    if ((msg.exclude_recent_frames() > 0 || msg.exclude_recent_ns() > 0) && msg.source().empty())
      return Refuse("query_options", "a query excluding its own recent frames must name its source");
  }
  return RequestStatus::Ok();
}

VladDescriptor TakeDescriptor(vpr_msgs::msg::Descriptor& msg) {
  VladDescriptor d;
  d.V = static_cast<int>(msg.num_words());
  d.K = static_cast<int>(msg.dim());
  d.words = std::move(msg.words());
  d.values = std::move(msg.values());
  return d;
}

ReferenceInfo ReferenceInfoOf(const vpr_msgs::msg::Descriptor& msg) {
  ReferenceInfo info;
  info.source = msg.source();
  info.frame = msg.frame();
  info.stamp_ns = StampNs(msg);
  info.frame_id = msg.header().frame_id();
  info.key = msg.idempotency_key();
  info.metadata = msg.metadata();
  info.regions = dds::FromWire(msg.regions());
  return info;
}

std::string EffectiveKeyOf(const vpr_msgs::msg::Descriptor& msg) {
  return msg.idempotency_key().empty() ? DefaultReferenceKey(msg.source(), msg.frame()) : msg.idempotency_key();
}

int64_t StampNs(const vpr_msgs::msg::Descriptor& msg) { return dds::Nanoseconds(msg.header().stamp()); }

std::string DescribeRequest(const vpr_msgs::msg::Descriptor& msg) {
  std::ostringstream os;
  os << "source '" << msg.source() << "' frame " << msg.frame() << " from client '" << msg.client_id()
     << "' (sequence " << msg.sequence_number() << ")";
  return os.str();
}

}  // namespace vpr::matcher
