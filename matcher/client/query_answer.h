// What a client gets back from the matcher, as library types (the wire's vpr::msg::Answer stays at
// the edge): the answer to a query, and the conversion from the wire.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "Answer.h"
#include "db/reference_database.h"

namespace vpr::client {

// Per-query parameters sent with a QUERY descriptor.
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
  float score = 0.f;
  std::string metadata;
};

struct QueryAnswer {
  std::vector<MatchInfo> matches;  // best first
  bool known_place = false;        // best score >= new_place_threshold
  float new_place_threshold = 0.f;
  float match_ms = 0.f;            // matcher time from receipt to answer
  std::string matcher_id;          // the shards' ids joined with ',' when several answered
  uint64_t database_size = 0;      // references in the matcher (all shards that answered) when it answered

  // Sharding: the matches are the merge of the shards in `shards_answered`. Partial when some shard
  // did not answer by the deadline or refused; `error` then says which and why.
  uint32_t shard_count = 1;
  std::vector<uint32_t> shards_answered;  // ascending
  bool partial = false;
  std::string error;
};

// Throws vpr::Error with the matcher's reason for an ANSWER_ERROR, and for an answer of another kind
// than `expected_kind` (the one a request of that kind is answered with).
void CheckAnswer(const vpr::msg::Answer& answer, uint8_t expected_kind);

// An ANSWER_MATCHES as a QueryAnswer (CheckAnswer first).
QueryAnswer ToQueryAnswer(const vpr::msg::Answer& answer);

// "ENROLLED", "MATCHES", "ERROR", "DONE", or the number.
std::string AnswerKindName(uint8_t kind);

}  // namespace vpr::client
