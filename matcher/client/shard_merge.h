// One result out of the answers every shard gave to one request (docs/dds.md, "Sharding"): a
// query's top-k lists merged into one, a command's completions checked. An unsharded matcher is one
// shard, so its single answer goes through here unchanged.
#pragma once

#include <chrono>
#include <string>

#include "Answer.h"
#include "answer_mailbox.h"
#include "query_answer.h"

namespace vpr::client {

// A query's (or a map request's) answers merged into one ANSWER_MATCHES (ANSWER_MAPPED), with which
// shards it covers:
// - matches: those of every shard that answered ANSWER_MATCHES, best score first (ties: lower
//   reference id), cut to the k asked for (0: the largest top_k the shards searched with). Each shard
//   sent its own top-k, so the cut is exactly the top-k over all their references;
// - known_place: the merged best score >= the threshold of the lowest shard that answered (one
//   shard's answer keeps its own known_place);
// - database_size: summed; match_ms: the slowest shard's; matcher_id: the ids joined with ',';
// - a map request: enrolled, reference_id and duplicate from the shard that owns it (the one whose
//   reference_id is not 0);
// - partial (some shard of shard_count missing): `error` names each missing shard and why (its
//   ANSWER_ERROR, or no answer within `timeout`).
// Throws vpr::Error (CheckAnswer's message: "matcher 'ID' refused request N: ...") when no shard
// answered with matches.
QueryAnswer MergeQueryAnswers(const Collected& collected, std::chrono::milliseconds timeout);

// A command answered by every shard: the lowest shard's ANSWER_DONE (database_size and removed summed). Throws
// vpr::Error with the first refusal (CheckAnswer's message), or naming the shards that did not answer
// within `timeout`.
vpr_msgs::msg::Answer CheckCommandAnswers(const Collected& collected, std::chrono::milliseconds timeout);

// The single wire Answer for a request of any kind (MatcherClient::WaitAnswer): an enrolment's
// answer; a query's merge (MergeQueryAnswers as a wire answer: shard_index 0, the shard_count, and
// for a partial merge `error` says what is missing) or, when no shard found matches, the lowest
// shard's refusal; a command's CheckCommandAnswers or the first refusal. Never throws.
vpr_msgs::msg::Answer CombinedAnswer(const Collected& collected, std::chrono::milliseconds timeout);

}  // namespace vpr::client
