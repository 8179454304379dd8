#include "request_validation.h"

#include <cmath>
#include <sstream>

#include "client/decode_guard.h"
#include "db/reference_database.h"

namespace vpr::matcher {

namespace {

// `kind`: the reason's label in the metrics (matcher_metrics.h), one per group of checks.
template <typename... Args>
RequestStatus Refuse(const char* kind, const Args&... args) {
  std::ostringstream os;
  (os << ... << args);
  return RequestStatus::Refused(os.str(), kind);
}

}  // namespace

RequestStatus ValidateDescriptor(const vpr::msg::Descriptor& msg, const VocabularyIdentity& vocabulary) {
  if (msg.role() == client::kUndecodableRole)
    return Refuse("undecodable", "the sample could not be decoded (truncated, or written with another version of Descriptor.idl)");
  if (msg.role() != vpr::msg::ROLE_REFERENCE && msg.role() != vpr::msg::ROLE_QUERY)
    return Refuse("role", "unknown role ", static_cast<int>(msg.role()), " (expected ", int{vpr::msg::ROLE_REFERENCE},
                  " = reference or ", int{vpr::msg::ROLE_QUERY}, " = query)");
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
  if (msg.source().size() > kMaxSourceLength)
    return Refuse("limit", "source name of ", msg.source().size(), " bytes exceeds the limit of ", kMaxSourceLength);
  if (msg.metadata().size() > kMaxMetadataLength)
    return Refuse("limit", "metadata of ", msg.metadata().size(), " bytes exceeds the limit of ", kMaxMetadataLength);
  if (msg.role() == vpr::msg::ROLE_QUERY) {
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

VladDescriptor TakeDescriptor(vpr::msg::Descriptor& msg) {
  VladDescriptor d;
  d.V = static_cast<int>(msg.num_words());
  d.K = static_cast<int>(msg.dim());
  d.words = std::move(msg.words());
  d.values = std::move(msg.values());
  return d;
}

ReferenceInfo ReferenceInfoOf(const vpr::msg::Descriptor& msg) {
  ReferenceInfo info;
  info.source = msg.source();
  info.frame = msg.frame();
  info.stamp_ns = StampNs(msg);
  info.metadata = msg.metadata();
  return info;
}

int64_t StampNs(const vpr::msg::Descriptor& msg) {
  return static_cast<int64_t>(msg.stamp().sec()) * 1000000000 + static_cast<int64_t>(msg.stamp().nanosec());
}

std::string DescribeRequest(const vpr::msg::Descriptor& msg) {
  std::ostringstream os;
  os << "source '" << msg.source() << "' frame " << msg.frame() << " from client '" << msg.client_id()
     << "' (sequence " << msg.sequence_number() << ")";
  return os.str();
}

}  // namespace vpr::matcher
