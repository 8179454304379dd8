#include "extractor/answer_table.h"

#include <algorithm>

#include "dds/wire_time.h"
#include "query_answer.h"

namespace vpr::extractor {

AnswerRecord UnansweredRecord(const FrameInfo& query, const std::string& error) {
  AnswerRecord r;
  r.source = query.source;
  r.frame = query.frame;
  r.stamp_ns = query.stamp_ns;
  r.frame_id = query.frame_id;
  r.error = error;
  return r;
}

AnswerRecord ToAnswerRecord(const FrameInfo& query, const vpr_msgs::msg::Answer& answer) {
  if (answer.kind() == vpr_msgs::msg::ANSWER_ERROR)
    return UnansweredRecord(query, answer.error().empty() ? "matcher error" : answer.error());
  // A map request's answer is its query's, with whether it was enrolled too.
  if (answer.kind() != vpr_msgs::msg::ANSWER_MATCHES && answer.kind() != vpr_msgs::msg::ANSWER_MAPPED)
    return UnansweredRecord(query, "unexpected answer kind " + vpr::client::AnswerKindName(answer.kind()));
  // The query's identity as this extractor sent it (the answer echoes the same).
  AnswerRecord r = UnansweredRecord(query, "");
  r.answered = true;
  for (const vpr_msgs::msg::Match& m : answer.matches()) {
    AnswerMatchRecord match;
    match.reference_id = m.reference_id();
    match.source = m.source();
    match.frame = m.frame();
    match.stamp_ns = dds::Nanoseconds(m.header().stamp());
    match.frame_id = m.header().frame_id();
    match.score = m.score();
    match.cosine = m.cosine();
    match.inliers = m.inliers();
    r.matches.push_back(std::move(match));
  }
  r.known_place = answer.known_place();
  r.decided_on = answer.decided_on();
  r.decision_value = answer.decision_value();
  r.threshold = answer.threshold();
  r.margin = answer.margin();
  r.reranked = answer.reranked();
  r.map_request = answer.kind() == vpr_msgs::msg::ANSWER_MAPPED;
  r.enrolled = r.map_request && answer.enrolled();
  r.sequence_valid = answer.sequence_valid();
  r.sequence_reference_id = answer.sequence_reference_id();
  r.sequence_reference_source = answer.sequence_reference_source();
  r.sequence_reference_frame = answer.sequence_reference_frame();
  r.sequence_score = answer.sequence_score();
  r.sequence_margin = answer.sequence_margin();
  r.sequence_length = answer.sequence_length();
  return r;
}

void AnswerTable::Add(AnswerRecord record) {
  std::lock_guard<std::mutex> lock(mutex_);
  rows_.push_back(std::move(record));
}

size_t AnswerTable::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return rows_.size();
}

std::vector<AnswerRecord> AnswerTable::Records(const std::vector<std::string>& source_order) const {
  std::vector<AnswerRecord> out;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    out = rows_;
  }
  auto rank = [&](const std::string& s) {
    return std::find(source_order.begin(), source_order.end(), s) - source_order.begin();
  };
  std::stable_sort(out.begin(), out.end(), [&](const AnswerRecord& a, const AnswerRecord& b) {
    const auto ra = rank(a.source), rb = rank(b.source);
    return ra != rb ? ra < rb : a.frame < b.frame;
  });
  return out;
}

void AnswerTable::WriteCsv(const std::string& path, const std::vector<std::string>& source_order) const {
  WriteAnswersCsv(path, Records(source_order));
}

}  // namespace vpr::extractor
