// What a client gets back from the matcher, as library types (the wire's vpr_msgs::msg::Answer stays
// at the edge): the answer to a query (or a map request), and the conversion from the wire.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "Answer.h"
#include "db/reference_database.h"

namespace vpr::client {

// Per-query parameters sent with a QUERY (or MAP) descriptor.
struct QueryOptions {
  int k = 0;                                 // matches wanted; 0 = the matcher's --top-k
  std::vector<std::string> include_sources;  // only references of these sources (empty = all)
  std::vector<std::string> exclude_sources;  // never these sources
  // Loop closure: leave out the querying source's own last M frames and its references younger
  // than an age, counted back from the query's frame and stamp (SearchParams::recent); 0 = off.
  int64_t exclude_recent_frames = 0;
  int64_t exclude_recent_ns = 0;
  // Shards to wait for (docs/dds.md, "Sharding"); 0 = ClientOptions::shards, else the shard_count the
  // first answer carries.
  uint32_t shards = 0;
};

// One matching reference, with what was enrolled with it.
struct MatchInfo {
  ReferenceId reference_id = 0;
  std::string source;
  int64_t frame = 0;
  int64_t stamp_ns = 0;    // the reference image's stamp, as enrolled
  std::string frame_id;    // and frame_id
  float score = 0.f;       // the final score (the order)
  float cosine = 0.f;      // the VLAD dot product
  uint32_t inliers = 0;    // spatial re-ranking's agreeing regions (0 when not re-ranked)
  std::string metadata;
};

struct QueryAnswer {
  // The request this answers, as the matcher echoed it: what a SLAM back end ties it to.
  std::string source;
  int64_t frame = 0;
  int64_t stamp_ns = 0;
  std::string frame_id;

  std::vector<MatchInfo> matches;  // best first
  bool known_place = false;        // the decision: decision_value >= threshold
  std::string decided_on;          // "cosine" | "reranked" | "margin" | "sequence" | "sequence-margin"
  float decision_value = 0.f;
  float threshold = 0.f;
  float margin = 0.f;              // best final score - best outside the best one's neighbourhood
  bool reranked = false;           // the scores are re-ranked (the query had a signature, re-ranking on)
  // Sequence matching of the query's source (an unsharded matcher with --sequence L); false / 0 when
  // off or when no line could be scored.
  bool sequence_valid = false;
  ReferenceId sequence_reference_id = 0;  // the reference the best sequence ends at
  std::string sequence_reference_source;
  int64_t sequence_reference_frame = 0;
  float sequence_score = 0.f;      // its mean cosine
  float sequence_margin = 0.f;     // minus the best sequence ending outside its neighbourhood
  uint32_t sequence_length = 0;    // queries used (< L while the stream fills after a restart)
  float match_ms = 0.f;            // matcher time from receipt to answer
  std::string matcher_id;          // the shards' ids joined with ',' when several answered
  uint64_t database_size = 0;      // references in the matcher (all shards that answered) when it answered

  // A map request (MatcherClient::Map): whether the frame was enrolled too, and as which reference;
  // duplicate: its idempotency key was already stored (reference_id is that one).
  bool enrolled = false;
  ReferenceId reference_id = 0;
  bool duplicate = false;

  // Sharding: the matches are the merge of the shards in `shards_answered`. Partial when some shard
  // did not answer by the deadline or refused; `error` then says which and why.
  uint32_t shard_count = 1;
  std::vector<uint32_t> shards_answered;  // ascending
  bool partial = false;
  std::string error;
};

// Throws vpr::Error with the matcher's reason for an ANSWER_ERROR, and for an answer of another kind
// than `expected_kind` (the one a request of that kind is answered with).
void CheckAnswer(const vpr_msgs::msg::Answer& answer, uint8_t expected_kind);

// An ANSWER_MATCHES or ANSWER_MAPPED as a QueryAnswer (CheckAnswer first, against `expected_kind`).
QueryAnswer ToQueryAnswer(const vpr_msgs::msg::Answer& answer, uint8_t expected_kind = vpr_msgs::msg::ANSWER_MATCHES);

// "ENROLLED", "MATCHES", "ERROR", "DONE", "MAPPED", or the number.
std::string AnswerKindName(uint8_t kind);

}  // namespace vpr::client
