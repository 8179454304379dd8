#include "answer_wire.h"

#include <algorithm>

#include "dds/wire_bounds.h"
#include "dds/wire_time.h"
#include "dds/wire_version.h"

namespace vpr::matcher {

namespace {

// `s` cut to `bound` bytes. Only references enrolled before the wire had bounds (the database allows
// longer sources and metadata) can reach this: their matches carry the cut value.
std::string Bounded(const std::string& s, uint32_t bound) { return s.size() <= bound ? s : s.substr(0, bound); }

}  // namespace

vpr_msgs::msg::Answer AnswerTo(const std::string& client_id, uint64_t sequence_number, const std::string& matcher_id,
                               uint64_t database_size, float threshold, const ShardIdentity& shard) {
  vpr_msgs::msg::Answer a;
  a.wire_version(dds::kWireVersion);
  a.client_id(client_id);
  a.sequence_number(sequence_number);
  a.matcher_id(matcher_id);
  a.database_size(database_size);
  a.threshold(threshold);
  a.known_place(false);
  a.shard_index(shard.index);
  a.shard_count(shard.count);
  return a;
}

void SetIdentity(vpr_msgs::msg::Answer& answer, const vpr_msgs::msg::Descriptor& request) {
  answer.source(request.source());
  answer.frame(request.frame());
  answer.header(request.header());
}

void SetEnrolled(vpr_msgs::msg::Answer& answer, ReferenceId reference_id, bool duplicate) {
  answer.kind(vpr_msgs::msg::ANSWER_ENROLLED);
  answer.reference_id(reference_id);
  answer.duplicate(duplicate);
}

void SetDecision(vpr_msgs::msg::Answer& answer, const DeciderAnswer& decision, const ShardIdentity& shard, int k) {
  answer.kind(vpr_msgs::msg::ANSWER_MATCHES);
  answer.top_k(static_cast<uint32_t>(k));
  const size_t n = std::min(static_cast<size_t>(k), decision.matches.size());
  std::vector<vpr_msgs::msg::Match>& out = answer.matches();
  out.clear();
  out.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const Candidate& c = decision.matches[i];
    const ReferenceInfo& info = decision.infos[i];
    vpr_msgs::msg::Match w;
    w.reference_id(shard.GlobalId(c.id));
    w.source(Bounded(info.source, dds::kMaxSourceBytes));
    w.frame(info.frame);
    w.header().stamp(dds::ToTime(info.stamp_ns));
    w.header().frame_id(Bounded(info.frame_id, dds::kMaxFrameIdBytes));
    w.score(c.score);
    w.cosine(c.cosine);
    w.inliers(static_cast<uint16_t>(std::clamp(c.inliers, 0, 65535)));
    w.metadata(Bounded(info.metadata, dds::kMaxMetadataBytes));
    out.push_back(std::move(w));
  }
  answer.margin(decision.margin);
  answer.reranked(decision.reranked);
  answer.decided_on(ToString(decision.decided_on));
  answer.decision_value(decision.decision_value);
  answer.threshold(decision.threshold);
  answer.known_place(decision.known_place);
  const bool sequence = decision.sequence_on && decision.sequence.valid;
  answer.sequence_valid(sequence);
  answer.sequence_reference_id(sequence ? shard.GlobalId(decision.sequence_reference_id) : 0);
  answer.sequence_reference_source(sequence ? Bounded(decision.sequence.best.source, dds::kMaxSourceBytes) : "");
  answer.sequence_reference_frame(sequence ? decision.sequence.best.frame : 0);
  answer.sequence_score(sequence ? decision.sequence.best.score : 0.f);
  answer.sequence_margin(sequence ? decision.sequence.margin : 0.f);
  answer.sequence_length(decision.sequence_on ? static_cast<uint32_t>(decision.sequence.length) : 0u);
}

void SetMapped(vpr_msgs::msg::Answer& answer, bool enrolled, ReferenceId reference_id, bool duplicate) {
  answer.kind(vpr_msgs::msg::ANSWER_MAPPED);
  answer.enrolled(enrolled);
  answer.reference_id(reference_id);
  answer.duplicate(duplicate);
}

void SetError(vpr_msgs::msg::Answer& answer, const std::string& reason) {
  answer.kind(vpr_msgs::msg::ANSWER_ERROR);
  answer.error(reason.size() <= dds::kMaxErrorBytes ? reason : reason.substr(0, dds::kMaxErrorBytes - 3) + "...");
  answer.matches().clear();
  answer.known_place(false);
  answer.reference_id(0);
  answer.enrolled(false);
  answer.duplicate(false);
}

void SetDone(vpr_msgs::msg::Answer& answer) { answer.kind(vpr_msgs::msg::ANSWER_DONE); }

void SetRemoved(vpr_msgs::msg::Answer& answer, uint64_t removed) {
  SetDone(answer);
  answer.removed(removed);
}

}  // namespace vpr::matcher
