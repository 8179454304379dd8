#include "answer_wire.h"

namespace vpr::matcher {

vpr::msg::Answer AnswerTo(const std::string& client_id, uint64_t sequence_number, const std::string& matcher_id,
                          uint64_t database_size, float new_place_threshold, const ShardIdentity& shard) {
  vpr::msg::Answer a;
  a.client_id(client_id);
  a.sequence_number(sequence_number);
  a.matcher_id(matcher_id);
  a.database_size(database_size);
  a.new_place_threshold(new_place_threshold);
  a.known_place(false);
  a.shard_index(shard.index);
  a.shard_count(shard.count);
  return a;
}

void SetEnrolled(vpr::msg::Answer& answer, ReferenceId reference_id) {
  answer.kind(vpr::msg::ANSWER_ENROLLED);
  answer.reference_id(reference_id);
}

void SetMatches(vpr::msg::Answer& answer, const std::vector<Match>& matches, const ReferenceDatabase& database,
                const ShardIdentity& shard, int k) {
  answer.kind(vpr::msg::ANSWER_MATCHES);
  answer.top_k(static_cast<uint32_t>(k));
  std::vector<vpr::msg::Match>& out = answer.matches();
  out.clear();
  out.reserve(matches.size());
  ReferenceInfo info;
  for (const Match& m : matches) {
    if (!database.GetInfo(m.id, &info)) continue;
    vpr::msg::Match w;
    w.reference_id(shard.GlobalId(m.id));
    w.source(info.source);
    w.frame(info.frame);
    w.score(m.score);
    w.metadata(info.metadata);
    out.push_back(std::move(w));
  }
  answer.known_place(!out.empty() && out.front().score() >= answer.new_place_threshold());
}

void SetError(vpr::msg::Answer& answer, const std::string& reason) {
  answer.kind(vpr::msg::ANSWER_ERROR);
  answer.error(reason);
  answer.matches().clear();
  answer.known_place(false);
}

void SetDone(vpr::msg::Answer& answer) { answer.kind(vpr::msg::ANSWER_DONE); }

void SetRemoved(vpr::msg::Answer& answer, uint64_t removed) {
  SetDone(answer);
  answer.removed(removed);
}

}  // namespace vpr::matcher
