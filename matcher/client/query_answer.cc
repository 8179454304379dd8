#include "query_answer.h"

#include "decode_guard.h"
#include "util/check.h"

namespace vpr::client {

std::string AnswerKindName(uint8_t kind) {
  switch (kind) {
    case vpr::msg::ANSWER_ENROLLED:
      return "ENROLLED";
    case vpr::msg::ANSWER_MATCHES:
      return "MATCHES";
    case vpr::msg::ANSWER_ERROR:
      return "ERROR";
    case vpr::msg::ANSWER_DONE:
      return "DONE";
  }
  return std::to_string(kind);
}

void CheckAnswer(const vpr::msg::Answer& answer, uint8_t expected_kind) {
  VPR_CHECK(answer.kind() != kUndecodableKind, "the answer to request ", answer.sequence_number(),
            " could not be decoded (truncated, or the matcher was built from another version of Answer.idl)");
  VPR_CHECK(answer.kind() != vpr::msg::ANSWER_ERROR, "matcher '", answer.matcher_id(), "' refused request ",
            answer.sequence_number(), ": ", answer.error());
  VPR_CHECK(answer.kind() == expected_kind, "matcher '", answer.matcher_id(), "' answered request ",
            answer.sequence_number(), " with ", AnswerKindName(answer.kind()), " where ",
            AnswerKindName(expected_kind), " was expected (incompatible matcher version?)");
}

QueryAnswer ToQueryAnswer(const vpr::msg::Answer& answer) {
  CheckAnswer(answer, vpr::msg::ANSWER_MATCHES);
  QueryAnswer q;
  q.known_place = answer.known_place();
  q.new_place_threshold = answer.new_place_threshold();
  q.match_ms = answer.match_ms();
  q.matcher_id = answer.matcher_id();
  q.database_size = answer.database_size();
  q.matches.reserve(answer.matches().size());
  for (const vpr::msg::Match& m : answer.matches()) {
    MatchInfo info;
    info.reference_id = m.reference_id();
    info.source = m.source();
    info.frame = m.frame();
    info.score = m.score();
    info.metadata = m.metadata();
    q.matches.push_back(std::move(info));
  }
  return q;
}

}  // namespace vpr::client
