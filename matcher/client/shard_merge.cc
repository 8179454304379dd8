#include "shard_merge.h"

#include <algorithm>

#include "util/check.h"

namespace vpr::client {

namespace {

using Millis = std::chrono::milliseconds;

// Which shards a merge covers, and what happened to the others.
struct Coverage {
  uint32_t shard_count = 1;
  std::vector<uint32_t> answered;
  std::vector<const vpr_msgs::msg::Answer*> refusals;  // by shard
  std::vector<std::string> problems;

  std::string Problems() const {
    std::string s;
    for (const std::string& p : problems) s += (s.empty() ? "" : "; ") + p;
    return s;
  }
};

std::string ShardName(uint32_t index, uint32_t count) {
  return "shard " + std::to_string(index) + " of " + std::to_string(count);
}

// CheckAnswer's message for an answer that is not of the expected kind.
std::string RefusalOf(const vpr_msgs::msg::Answer& a, uint8_t expected_kind) {
  try {
    CheckAnswer(a, expected_kind);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// The answers of shards [0, shard_count) of kind `kind`, lowest shard first; everything else
// described in `coverage`.
std::vector<const vpr_msgs::msg::Answer*> Classify(const Collected& c, uint8_t kind, Millis timeout, Coverage* coverage) {
  coverage->shard_count = std::max<uint32_t>(1, c.shard_count);
  const uint32_t n = coverage->shard_count;
  std::vector<const vpr_msgs::msg::Answer*> by_shard(n, nullptr);
  for (const vpr_msgs::msg::Answer& a : c.answers) {
    if (a.shard_index() < n) {
      by_shard[a.shard_index()] = &a;
    } else {
      coverage->problems.push_back("matcher '" + a.matcher_id() + "' answered as " +
                                   ShardName(a.shard_index(), a.shard_count()) + " but " + std::to_string(n) +
                                   " shards were expected (are all shards started with the same --shards?)");
    }
  }
  std::vector<const vpr_msgs::msg::Answer*> ok;
  for (uint32_t s = 0; s < n; ++s) {
    const vpr_msgs::msg::Answer* a = by_shard[s];
    if (!a) {
      coverage->problems.push_back(ShardName(s, n) + " did not answer within " + std::to_string(timeout.count()) +
                                   " ms");
    } else if (a->kind() == kind) {
      ok.push_back(a);
      coverage->answered.push_back(s);
    } else {
      coverage->refusals.push_back(a);
      coverage->problems.push_back((n > 1 ? ShardName(s, n) + ": " : "") + RefusalOf(*a, kind));
    }
  }
  return ok;
}

// The matches of `answers` merged (see MergeQueryAnswers), as one wire answer.
vpr_msgs::msg::Answer MergeMatches(const std::vector<const vpr_msgs::msg::Answer*>& answers, int k, uint32_t shard_count) {
  vpr_msgs::msg::Answer merged = *answers.front();
  std::vector<vpr_msgs::msg::Match>& out = merged.matches();
  out.clear();
  uint32_t searched_k = 0;
  uint64_t database_size = 0;
  float match_ms = 0.f;
  std::string ids;
  for (const vpr_msgs::msg::Answer* a : answers) {
    out.insert(out.end(), a->matches().begin(), a->matches().end());
    searched_k = std::max<uint32_t>({searched_k, a->top_k(), static_cast<uint32_t>(a->matches().size())});
    database_size += a->database_size();
    match_ms = std::max(match_ms, a->match_ms());
    ids += (ids.empty() ? "" : ",") + a->matcher_id();
  }
  // A map request is enrolled by the shard that owns it (the others answer enrolled = false, id 0).
  for (const vpr_msgs::msg::Answer* a : answers) {
    if (a->reference_id() == 0) continue;
    merged.reference_id(a->reference_id());
    merged.enrolled(a->enrolled());
    merged.duplicate(a->duplicate());
  }
  std::sort(out.begin(), out.end(), [](const vpr_msgs::msg::Match& a, const vpr_msgs::msg::Match& b) {
    return a.score() != b.score() ? a.score() > b.score() : a.reference_id() < b.reference_id();
  });
  const size_t keep = k > 0 ? static_cast<size_t>(k) : searched_k;
  if (out.size() > keep) out.resize(keep);
  // One shard's answer keeps its own verdict (as without sharding); several: the merged best decides,
  // by its cosine or its final score (shards decide on nothing else: matcher/decision_flags.h). The
  // margin of the merged list is not computed here (the answer does not carry the list's length).
  if (answers.size() > 1) {
    float best = out.empty() ? 0.f : out.front().score();
    if (merged.decided_on() == "cosine")
      for (const vpr_msgs::msg::Match& m : out) best = std::max(best, m.cosine());
    merged.decision_value(best);
    merged.known_place(!out.empty() && best >= merged.threshold());
    merged.margin(0.f);
  }
  merged.database_size(database_size);
  merged.match_ms(match_ms);
  merged.matcher_id(ids);
  merged.shard_index(0);
  merged.shard_count(shard_count);
  merged.top_k(static_cast<uint32_t>(keep));
  return merged;
}

// The kind a search is answered with: MAPPED for a map request, MATCHES for a query.
uint8_t MatchesKindOf(const Expectation& e) {
  return e.request == Expectation::Request::kMap ? vpr_msgs::msg::ANSWER_MAPPED : vpr_msgs::msg::ANSWER_MATCHES;
}

}  // namespace

QueryAnswer MergeQueryAnswers(const Collected& collected, Millis timeout) {
  Coverage coverage;
  const uint8_t kind = MatchesKindOf(collected.expectation);
  const std::vector<const vpr_msgs::msg::Answer*> ok = Classify(collected, kind, timeout, &coverage);
  if (ok.empty()) {
    if (!coverage.refusals.empty()) CheckAnswer(*coverage.refusals.front(), kind);
    Fail("no shard answered the query: ", coverage.Problems());
  }
  QueryAnswer q = ToQueryAnswer(MergeMatches(ok, collected.expectation.k, coverage.shard_count), kind);
  q.shard_count = coverage.shard_count;
  q.shards_answered = coverage.answered;
  q.partial = coverage.answered.size() < coverage.shard_count;
  q.error = coverage.Problems();
  return q;
}

vpr_msgs::msg::Answer CheckCommandAnswers(const Collected& collected, Millis timeout) {
  Coverage coverage;
  const std::vector<const vpr_msgs::msg::Answer*> done = Classify(collected, vpr_msgs::msg::ANSWER_DONE, timeout, &coverage);
  if (!coverage.refusals.empty()) CheckAnswer(*coverage.refusals.front(), vpr_msgs::msg::ANSWER_DONE);
  VPR_CHECK(coverage.problems.empty() && !done.empty(), "request ",
            collected.answers.empty() ? 0 : collected.answers.front().sequence_number(), ": ", coverage.Problems());
  vpr_msgs::msg::Answer a = *done.front();
  uint64_t database_size = 0, removed = 0;
  for (const vpr_msgs::msg::Answer* d : done) {
    database_size += d->database_size();
    removed += d->removed();
  }
  a.database_size(database_size);
  a.removed(removed);
  return a;
}

vpr_msgs::msg::Answer CombinedAnswer(const Collected& collected, Millis timeout) {
  if (collected.answers.empty()) {
    vpr_msgs::msg::Answer none;
    none.kind(vpr_msgs::msg::ANSWER_ERROR);
    none.error("no answer within " + std::to_string(timeout.count()) + " ms");
    return none;
  }
  if (!collected.expectation.every_shard()) return collected.answers.front();
  const bool query = collected.expectation.request != Expectation::Request::kCommand;
  Coverage coverage;
  const std::vector<const vpr_msgs::msg::Answer*> ok =
      Classify(collected, query ? MatchesKindOf(collected.expectation) : vpr_msgs::msg::ANSWER_DONE, timeout, &coverage);
  if (!coverage.refusals.empty() && (!query || ok.empty())) return *coverage.refusals.front();
  if (ok.empty()) return collected.answers.front();  // only shards that were not expected answered
  vpr_msgs::msg::Answer a = query ? MergeMatches(ok, collected.expectation.k, coverage.shard_count) : *ok.front();
  if (!query) {
    uint64_t database_size = 0;
    for (const vpr_msgs::msg::Answer* d : ok) database_size += d->database_size();
    a.database_size(database_size);
  }
  a.error(coverage.Problems());
  return a;
}

}  // namespace vpr::client
