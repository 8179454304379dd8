// One query's whole decision against a reference database (issue 12): the VLAD search, the
// single-image decision list re-ranked by region signatures with its margin
// (decision/single_image.h), sequence matching of the query's source stream
// (decision/sequence_matcher.h, state per source in decision/sequence_streams.h) and the known-place
// decision on a chosen variable and threshold. vpr-matcher answers every query through it and
// `vpr eval` decides its traverses through it (eval/traverse_decisions.h), so the services' numbers
// and the offline ones are the same by construction.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "db/reference_database.h"
#include "decision/decision_variable.h"
#include "decision/sequence_streams.h"
#include "decision/single_image.h"

namespace vpr {

struct DeciderOptions {
  SingleImageOptions single;         // the decision list (K), re-ranking (tolerance, weight), margin window
  bool sequence = false;             // sequence matching of each query source's stream
  SequenceOptions sequence_options;  // its length, speeds, gaps, margin window
  DecisionVariable decide_on = DecisionVariable::kMargin;  // known place = this variable >= threshold
  float threshold = 0.0852f;         // in the variable's units; default: margin at precision 0.99 (docs/results.md)
  int max_streams = 64;              // query sources whose sequence history is kept (least recently used forgotten)
  // Throws vpr::Error for a bad setting, and for a sequence variable without sequence matching.
  void Check() const;
};

// One query: its descriptor and region signature, who sent it and when, and how to search.
struct DeciderQuery {
  VladDescriptor descriptor;
  RegionSignature regions;   // empty: no re-ranking for this query
  std::string source;        // the query stream (robot / camera)
  int64_t frame = 0;         // its frame within the stream
  int64_t stamp_ns = 0;      // capture time (sequence time gaps), 0 when unknown
  // k: matches wanted (the decision list is always whole, see DeciderAnswer::matches); source filters;
  // recent exclusion (its source, frame and stamp are set from the fields above).
  SearchParams params;
};

struct DeciderAnswer {
  // Best first: the decision list (the K best by cosine, by final score), then further references by
  // cosine up to params.k in all. Never fewer than the whole list, so that shards can be merged
  // (MergeSingleImage); the caller trims to what it was asked for. Ids are the database's.
  std::vector<Candidate> matches;
  std::vector<ReferenceInfo> infos;  // parallel to matches, without their region signatures
  size_t list_size = 0;              // the first list_size matches are the decision list
  float best_cosine = 0.f;           // the highest cosine (0 with no match)
  float margin = 0.f;                // of the decision list (decision/margin.h)
  bool reranked = false;             // re-ranking ran (on, and the query has a signature)
  int without_signature = 0;         // references of the list ranked by cosine alone: they have no signature
  bool sequence_on = false;          // sequence matching ran for this query
  SequenceResult sequence;           // its result (valid, best, margin, length < L while filling, restarted)
  ReferenceId sequence_reference_id = 0;       // the reference the best sequence ends at (0: none)
  std::vector<std::string> sequence_skipped;   // reference sources too sparse for a row (db/source_scores.h)
  DecisionVariable decided_on = DecisionVariable::kMargin;
  float decision_value = 0.f;        // the variable's value; 0 when unavailable (no match, no sequence)
  float threshold = 0.f;
  bool known_place = false;          // the variable is available and decision_value >= threshold
};

// The decision variable's value of an answer, and whether it is available.
bool DecisionValue(const DeciderAnswer& answer, DecisionVariable variable, float* value);

// Thread-safety: Decide may run on several threads at once (searches are concurrent). Sequence
// state is per query source: a source's queries must reach the sequence step in their order, which
// tickets ensure (SequenceStreams): take one per query with Admit in arrival order, on one thread,
// then Decide with it on any. Decide without a ticket admits the query itself, for callers that
// decide each source's queries one after the other. The database may change between queries.
class QueryDecider {
 public:
  using Ticket = SequenceStreams::Ticket;

  QueryDecider(const ReferenceDatabase& database, DeciderOptions options);

  // The query's place in its source's stream (an empty ticket when sequence matching is off).
  Ticket Admit(const std::string& source);
  // Throws vpr::Error (naming the problem, nothing changed but the ticket given up) for a descriptor
  // the database refuses, a ticket of another source or a malformed signature.
  DeciderAnswer Decide(DeciderQuery query, Ticket ticket);
  DeciderAnswer Decide(DeciderQuery query);

  const DeciderOptions& options() const { return options_; }

 private:
  const ReferenceDatabase& database_;
  const DeciderOptions options_;
  std::unique_ptr<SequenceStreams> streams_;  // with options.sequence
};

}  // namespace vpr
