#include "answer_wire.h"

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

void SetMatches(vpr_msgs::msg::Answer& answer, const std::vector<Match>& matches, const ReferenceDatabase& database,
                const ShardIdentity& shard, int k) {
  answer.kind(vpr_msgs::msg::ANSWER_MATCHES);
  answer.top_k(static_cast<uint32_t>(k));
  std::vector<vpr_msgs::msg::Match>& out = answer.matches();
  out.clear();
  out.reserve(matches.size());
  ReferenceInfo info;
  for (const Match& m : matches) {
    if (!database.GetInfo(m.id, &info)) continue;
    vpr_msgs::msg::Match w;
    w.reference_id(shard.GlobalId(m.id));
    w.source(Bounded(info.source, dds::kMaxSourceBytes));
    w.frame(info.frame);
    w.header().stamp(dds::ToTime(info.stamp_ns));
    w.header().frame_id(Bounded(info.frame_id, dds::kMaxFrameIdBytes));
    w.score(m.score);
    w.cosine(m.score);
    w.inliers(0);
    w.metadata(Bounded(info.metadata, dds::kMaxMetadataBytes));
    out.push_back(std::move(w));
  }
  answer.decided_on("cosine");
  answer.decision_value(out.empty() ? 0.f : out.front().score());
  answer.known_place(!out.empty() && out.front().score() >= answer.threshold());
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
