#include "query_answer.h"

#include "dds/decode_guard.h"
#include "dds/wire_time.h"
#include "util/check.h"

namespace vpr::client {

std::string AnswerKindName(uint8_t kind) {
  switch (kind) {
    case vpr_msgs::msg::ANSWER_ENROLLED:
      return "ENROLLED";
    case vpr_msgs::msg::ANSWER_MATCHES:
      return "MATCHES";
    case vpr_msgs::msg::ANSWER_ERROR:
      return "ERROR";
    case vpr_msgs::msg::ANSWER_DONE:
      return "DONE";
    case vpr_msgs::msg::ANSWER_MAPPED:
      return "MAPPED";
  }
  return std::to_string(kind);
}

void CheckAnswer(const vpr_msgs::msg::Answer& answer, uint8_t expected_kind) {
  VPR_CHECK(!dds::IsUndecodable(answer), "the answer to request ", answer.sequence_number(),
            " could not be decoded: ", dds::UndecodableReason(answer));
  VPR_CHECK(answer.kind() != vpr_msgs::msg::ANSWER_ERROR, "matcher '", answer.matcher_id(), "' refused request ",
            answer.sequence_number(), ": ", answer.error());
  VPR_CHECK(answer.kind() == expected_kind, "matcher '", answer.matcher_id(), "' answered request ",
            answer.sequence_number(), " with ", AnswerKindName(answer.kind()), " where ",
            AnswerKindName(expected_kind), " was expected (incompatible matcher version?)");
}

QueryAnswer ToQueryAnswer(const vpr_msgs::msg::Answer& answer, uint8_t expected_kind) {
  CheckAnswer(answer, expected_kind);
  QueryAnswer q;
  q.source = answer.source();
  q.frame = answer.frame();
  q.stamp_ns = dds::Nanoseconds(answer.header().stamp());
  q.frame_id = answer.header().frame_id();
  q.known_place = answer.known_place();
  q.decided_on = answer.decided_on();
  q.decision_value = answer.decision_value();
  q.threshold = answer.threshold();
  q.margin = answer.margin();
  q.reranked = answer.reranked();
  q.sequence_valid = answer.sequence_valid();
  q.sequence_reference_id = answer.sequence_reference_id();
  q.sequence_reference_source = answer.sequence_reference_source();
  q.sequence_reference_frame = answer.sequence_reference_frame();
  q.sequence_score = answer.sequence_score();
  q.sequence_margin = answer.sequence_margin();
  q.sequence_length = answer.sequence_length();
  q.match_ms = answer.match_ms();
  q.matcher_id = answer.matcher_id();
  q.database_size = answer.database_size();
  q.enrolled = answer.enrolled();
  q.reference_id = answer.reference_id();
  q.duplicate = answer.duplicate();
  q.matches.reserve(answer.matches().size());
  for (const vpr_msgs::msg::Match& m : answer.matches()) {
    MatchInfo info;
    info.reference_id = m.reference_id();
    info.source = m.source();
    info.frame = m.frame();
    info.stamp_ns = dds::Nanoseconds(m.header().stamp());
    info.frame_id = m.header().frame_id();
    info.score = m.score();
    info.cosine = m.cosine();
    info.inliers = m.inliers();
    info.metadata = m.metadata();
    q.matches.push_back(std::move(info));
  }
  return q;
}

}  // namespace vpr::client
