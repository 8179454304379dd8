#include "decision/query_decider.h"

#include <algorithm>
#include <cmath>

#include "util/check.h"

namespace vpr {

void DeciderOptions::Check() const {
  single.Check();
  if (sequence) sequence_options.Check();
  VPR_CHECK(!IsSequenceVariable(decide_on) || sequence, "decision: deciding on '", ToString(decide_on),
            "' needs sequence matching (a sequence length L >= 1)");
  VPR_CHECK(std::isfinite(threshold), "decision: the threshold must be a number, got ", threshold);
  VPR_CHECK(max_streams >= 1, "decision: at least one query stream must be kept, got ", max_streams);
}

bool DecisionValue(const DeciderAnswer& answer, DecisionVariable variable, float* value) {
  switch (variable) {
    case DecisionVariable::kCosine:
    case DecisionVariable::kReranked:
    case DecisionVariable::kMargin:
      if (answer.matches.empty()) return false;
      *value = variable == DecisionVariable::kCosine     ? answer.best_cosine
               : variable == DecisionVariable::kReranked ? answer.matches.front().score
                                                         : answer.margin;
      return true;
    case DecisionVariable::kSequence:
    case DecisionVariable::kSequenceMargin:
      if (!answer.sequence_on || !answer.sequence.valid) return false;
      *value = variable == DecisionVariable::kSequence ? answer.sequence.best.score : answer.sequence.margin;
      return true;
  }
  return false;
}

QueryDecider::QueryDecider(const ReferenceDatabase& database, DeciderOptions options)
    : database_(database), options_(std::move(options)) {
  options_.Check();
  if (options_.sequence) streams_ = std::make_unique<SequenceStreams>(options_.sequence_options, options_.max_streams);
}

QueryDecider::Ticket QueryDecider::Admit(const std::string& source) {
  return streams_ ? streams_->Admit(source) : Ticket{};
}

DeciderAnswer QueryDecider::Decide(DeciderQuery query) {
  Ticket ticket = Admit(query.source);
  return Decide(std::move(query), std::move(ticket));
}

namespace {

// The row of `source` among (source, first frame) pairs, or -1.
int RowOf(const std::vector<std::pair<std::string, int64_t>>& rows, const std::string& source) {
  for (size_t i = 0; i < rows.size(); ++i)
    if (rows[i].first == source) return static_cast<int>(i);
  return -1;
}

}  // namespace

DeciderAnswer QueryDecider::Decide(DeciderQuery query, Ticket ticket) {
  VPR_CHECK(!streams_ || ticket.valid(), "decision: a query of source '", query.source,
            "' without its ticket (QueryDecider::Admit)");
  VPR_CHECK(!ticket.valid() || ticket.source() == query.source, "decision: a query of source '", query.source,
            "' with the ticket of source '", ticket.source(), "'");
  try {
    query.regions.Validate();
  } catch (const Error& e) {
    Fail("decision: the query's region signature: ", e.what());
  }
  SearchParams params = std::move(query.params);
  params.recent.source = query.source;
  params.recent.frame = query.frame;
  params.recent.stamp_ns = query.stamp_ns;
  const size_t list_length = static_cast<size_t>(options_.single.candidates);
  params.k = std::max(params.k, options_.single.candidates);

  ScoresBySource all;
  const std::vector<Match> found = streams_ ? database_.SearchAndScoreAll(query.descriptor, params, &all)
                                            : database_.Search(query.descriptor, params);
  // `found` is in cosine order (db/top_k.h: higher score, then lower id: CosineBefore's order).
  std::vector<Candidate> by_cosine;
  std::vector<ReferenceInfo> infos;
  for (const Match& m : found) {
    ReferenceInfo info;
    if (!database_.GetInfo(m.id, &info)) continue;  // removed since the search: not offered
    by_cosine.push_back({m.id, info.source, info.frame, m.score, m.score, -1});
    infos.push_back(std::move(info));
  }
  const size_t listed = std::min(list_length, by_cosine.size());
  auto info_of = [&](ReferenceId id) -> ReferenceInfo& {  // of a reference in the list
    for (size_t i = 0; i < listed; ++i)
      if (by_cosine[i].id == id) return infos[i];
    Fail("decision: internal: reference ", id, " is not in the decision list");
  };
  const SingleImageDecision single = DecideSingleImage(
      query.regions, std::vector<Candidate>(by_cosine.begin(), by_cosine.begin() + static_cast<std::ptrdiff_t>(listed)),
      [&](const Candidate& c) { return &info_of(c.id).regions; }, options_.single);

  DeciderAnswer answer;
  answer.list_size = single.candidates.size();
  answer.matches = single.candidates;
  for (const Candidate& c : single.candidates) answer.infos.push_back(std::move(info_of(c.id)));
  for (size_t i = listed; i < by_cosine.size(); ++i) {
    answer.matches.push_back(by_cosine[i]);
    answer.infos.push_back(std::move(infos[i]));
  }
  for (ReferenceInfo& info : answer.infos) info.regions = RegionSignature{};
  answer.best_cosine = by_cosine.empty() ? 0.f : by_cosine.front().cosine;
  answer.margin = single.margin;
  answer.reranked = single.reranked;
  if (single.reranked)
    for (const Candidate& c : single.candidates) answer.without_signature += c.inliers < 0;

  if (streams_) {
    std::vector<std::pair<std::string, int64_t>> rows;
    for (const SourceScores& r : all.rows) rows.emplace_back(r.source, r.first_frame);
    answer.sequence_on = true;
    answer.sequence = streams_->Push(ticket, query.frame, query.stamp_ns, std::move(all.rows));
    answer.sequence_skipped = std::move(all.skipped_sources);
    if (answer.sequence.valid) {
      const int row = RowOf(rows, answer.sequence.best.source);
      VPR_CHECK(row >= 0, "decision: internal: the sequence ends in source '", answer.sequence.best.source,
                "', which the query did not score");
      answer.sequence_reference_id =
          all.ids[static_cast<size_t>(row)][static_cast<size_t>(answer.sequence.best.frame - rows[row].second)];
    }
  }

  answer.decided_on = options_.decide_on;
  answer.threshold = options_.threshold;
  float value = 0.f;
  const bool available = DecisionValue(answer, options_.decide_on, &value);
  answer.decision_value = available ? value : 0.f;
  answer.known_place = available && value >= options_.threshold;
  return answer;
}

}  // namespace vpr
